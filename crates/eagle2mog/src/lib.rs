//! eagle2mog (under construction in this session)
