//! mog2rad (under construction in this session)
