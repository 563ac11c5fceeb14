//! Re-planning for a moved head: the answers to "what now?" once the head is not where the
//! schedule was planned for. So far its first decision's question, whether the current plan is
//! still certified against the head where it now is (`certify`, [`certify_remainder`]): the
//! schedule's own motions from a time on, proven one by one by the certified motion check with
//! each phase's rules (what is held, the contacts allowed) from the plan and the scene's margin
//! widened by what is not known about the head (its reported pose's error, its motion during the
//! latency), up to where the first one is not.

mod certify;

pub use certify::{certify_remainder, Certified, CertifyError, CertifyFailure};
