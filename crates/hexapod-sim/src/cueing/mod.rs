//! Motion cueing: what a pilot on the platform feels, against what the
//! aircraft would make them feel. [`perception`] models the vestibular
//! organs — otoliths for the specific force, semicircular canals for the
//! angular velocity — as exactly discretized linear filters, so that a
//! cueing law can be judged by the difference of the two perceptions
//! (`docs/motion-cueing.md`).

pub mod lti;
pub mod perception;
pub mod washout;
