//! render (under construction in this session)
