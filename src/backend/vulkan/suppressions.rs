//! Validation messages lucerna suppresses, by VUID, each with the reason it cannot be fixed.
//!
//! This is the only place a validation message may be silenced. Keep it short: every entry is a
//! bug somewhere (ours, the driver's or the layer's) that we could not fix on our side.

/// `(message id name, reason)` pairs. A message whose `pMessageIdName` equals an entry is
/// logged at debug level and not counted.
pub const SUPPRESSED: &[(&str, &str)] = &[
    // Debian 12's layer (1.3.239) on lavapipe emits nothing we need to hide today. Add entries
    // here with the VUID and a reason, never anywhere else.
];

/// True when the message named `id_name` is listed in [`SUPPRESSED`].
pub fn is_suppressed(id_name: &str) -> bool {
    SUPPRESSED.iter().any(|(vuid, _)| *vuid == id_name)
}
