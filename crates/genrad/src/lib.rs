//! genrad (under construction in this session)
