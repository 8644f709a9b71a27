//! gltf2mog (under construction in this session)
