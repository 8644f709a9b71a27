//! radcal (under construction in this session)
