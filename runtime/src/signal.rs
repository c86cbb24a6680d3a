//! Signal post-processing of time histories.
