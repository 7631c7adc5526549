//! Skill plugins.
