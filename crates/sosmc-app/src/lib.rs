//! The SOSMC lab front end (placeholder until the front end lands).
