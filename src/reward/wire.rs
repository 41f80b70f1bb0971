//! How weight and feature vectors are written in files: as many numbers as the world has
//! features, without trailing exact zeros and never fewer than five. The paper world's vectors
//! (whose entries past the fifth are always exactly 0) are written with five, as every journal
//! before the road world was, and `road-6`'s with six; a vector read with fewer than ten gets
//! zeros after them. Lossless: the vector read back is the one written.

use super::{W_DIM, Weights};
use serde::de::Error;
use serde::ser::SerializeSeq;
use serde::{Deserialize, Deserializer, Serializer};

/// Entries written: up to the last nonzero one, at least 5.
fn written(w: &Weights) -> usize {
    (5..W_DIM).rev().find(|&i| w[i] != 0.0).map_or(5, |i| i + 1)
}

pub fn serialize<S: Serializer>(w: &Weights, s: S) -> Result<S::Ok, S::Error> {
    let n = written(w);
    let mut seq = s.serialize_seq(Some(n))?;
    for x in &w[..n] {
        seq.serialize_element(x)?;
    }
    seq.end()
}

pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Weights, D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    from_slice(&v).map_err(D::Error::custom)
}

/// The entries of `w` as written (5 for the paper world's vectors).
pub fn shown(w: &Weights) -> &[f64] {
    &w[..written(w)]
}

/// 5 … 10 numbers as a weight vector.
pub fn from_slice(v: &[f64]) -> Result<Weights, String> {
    if !(5..=W_DIM).contains(&v.len()) {
        return Err(format!("expected 5 to {W_DIM} numbers, got {}", v.len()));
    }
    let mut w = [0.0; W_DIM];
    w[..v.len()].copy_from_slice(v);
    Ok(w)
}

/// The same for a list of (vector, answer) pairs (a journal header's reference answers).
pub mod pairs {
    use super::super::{Answer, Weights};
    use serde::ser::SerializeSeq;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct Pair(#[serde(with = "super")] Weights, Answer);

    pub fn serialize<S: Serializer>(v: &[(Weights, Answer)], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for (w, a) in v {
            seq.serialize_element(&Pair(*w, *a))?;
        }
        seq.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<(Weights, Answer)>, D::Error> {
        let v: Vec<Pair> = Vec::deserialize(d)?;
        Ok(v.into_iter().map(|Pair(w, a)| (w, a)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct Holder(#[serde(with = "super")] Weights);

    #[test]
    fn five_for_the_paper_six_for_road_6_ten_for_the_road() {
        let mut w = [0.0; W_DIM];
        w[..5].copy_from_slice(&[0.1, 0.2, 0.3, 0.4, 0.5]);
        let paper = Holder(w);
        let text = serde_json::to_string(&paper).expect("json");
        assert_eq!(text, "[0.1,0.2,0.3,0.4,0.5]");
        assert_eq!(serde_json::from_str::<Holder>(&text).expect("back"), paper);
        w[5] = -0.6;
        let road6 = Holder(w);
        let text = serde_json::to_string(&road6).expect("json");
        assert_eq!(text, "[0.1,0.2,0.3,0.4,0.5,-0.6]");
        assert_eq!(serde_json::from_str::<Holder>(&text).expect("back"), road6);
        w[9] = 0.7;
        let road = Holder(w);
        let text = serde_json::to_string(&road).expect("json");
        assert_eq!(text, "[0.1,0.2,0.3,0.4,0.5,-0.6,0.0,0.0,0.0,0.7]");
        assert_eq!(serde_json::from_str::<Holder>(&text).expect("back"), road);
        assert!(serde_json::from_str::<Holder>("[1,2,3,4]").is_err());
        assert!(serde_json::from_str::<Holder>("[1,2,3,4,5,6,7,8,9,10,11]").is_err());
    }
}
