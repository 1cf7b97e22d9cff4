//! Serde of a per-joint [`JointVector`] as a list of one value per joint: at most
//! [`MAX_DOF`] values, the entries past the list unset (NaN), so that a config's
//! `validated(dof)` can tell a list shorter than the chain from one that fits.

use regrasp_kinematics::serial_chain::{JointVector, MAX_DOF};
use serde::de::{Error, SeqAccess, Visitor};
use serde::{Deserializer, Serializer};

pub fn serialize<S: Serializer>(v: &JointVector, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(v.iter())
}

pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<JointVector, D::Error> {
    deserializer.deserialize_seq(JointValues)
}

struct JointValues;

impl<'de> Visitor<'de> for JointValues {
    type Value = JointVector;

    fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "a list of at most {MAX_DOF} floats, one per joint")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<JointVector, A::Error> {
        let mut out = JointVector::repeat(f64::NAN);
        let mut n = 0;
        while let Some(value) = seq.next_element::<f64>()? {
            if n == MAX_DOF {
                return Err(A::Error::invalid_length(n + 1, &self));
            }
            out[n] = value;
            n += 1;
        }
        Ok(out)
    }
}
