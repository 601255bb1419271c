//! Recipes: the variable lists agreed in setup replies, and the encoding of their fields in data packages.

use super::error::RtdeError;
use super::packet::SetupType;
use super::types::{RtdeType, Value};

/// A set-up output recipe: what each data package from the controller carries, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputRecipe {
    /// `None` under protocol 1, which has a single unnumbered output recipe.
    pub id: Option<u8>,
    /// Output variable names, in package order.
    pub names: Vec<String>,
    /// The controller's type for each name.
    pub types: Vec<RtdeType>,
    /// Requested package rate (Hz); under protocol 1 the controller's own rate.
    pub frequency: f64,
}

/// A set-up input recipe: what each data package to the controller must carry, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct InputRecipe {
    /// The recipe id the controller assigned; input data packages carry it.
    pub id: u8,
    /// Input variable names, in package order.
    pub names: Vec<String>,
    /// The controller's type for each name.
    pub types: Vec<RtdeType>,
}

/// Checks a setup reply against the request: NOT_FOUND and IN_USE become errors naming the variables.
pub fn accept_types(names: &[String], types: &[SetupType]) -> Result<Vec<RtdeType>, RtdeError> {
    if names.len() != types.len() {
        return Err(RtdeError::TypeCount { expected: names.len(), got: types.len() });
    }
    let pick = |want: SetupType| -> Vec<String> {
        names.iter().zip(types).filter(|(_, t)| **t == want).map(|(n, _)| n.clone()).collect()
    };
    let not_found = pick(SetupType::NotFound);
    if !not_found.is_empty() {
        return Err(RtdeError::NotFound { names: not_found });
    }
    let in_use = pick(SetupType::InUse);
    if !in_use.is_empty() {
        return Err(RtdeError::InUse { names: in_use });
    }
    Ok(types.iter().filter_map(|t| if let SetupType::Type(t) = t { Some(*t) } else { None }).collect())
}

/// Concatenates values after checking them against the recipe's types.
pub fn encode_fields(id: u8, names: &[String], types: &[RtdeType], values: &[Value]) -> Result<Vec<u8>, RtdeError> {
    if values.len() != types.len() {
        return Err(RtdeError::ValueCount { recipe: id, expected: types.len(), got: values.len() });
    }
    let mut out = Vec::with_capacity(types.iter().map(|t| t.size()).sum());
    for ((name, ty), v) in names.iter().zip(types).zip(values) {
        if v.rtde_type() != *ty {
            return Err(RtdeError::TypeMismatch { name: name.clone(), expected: ty.name(), got: v.rtde_type().name() });
        }
        v.encode(&mut out);
    }
    Ok(out)
}

/// Splits a payload into values of the recipe's types; its length must match exactly.
pub fn decode_fields(id: u8, types: &[RtdeType], payload: &[u8]) -> Result<Vec<Value>, RtdeError> {
    let expected: usize = types.iter().map(|t| t.size()).sum();
    if payload.len() != expected {
        return Err(RtdeError::PayloadLength { recipe: id, expected, got: payload.len() });
    }
    let mut at = 0;
    types
        .iter()
        .map(|t| {
            let v = Value::decode(*t, &payload[at..at + t.size()]);
            at += t.size();
            v
        })
        .collect()
}

impl OutputRecipe {
    /// Decodes the fields of a data package addressed to `recipe_id`.
    pub fn decode(&self, recipe_id: Option<u8>, payload: &[u8]) -> Result<Vec<Value>, RtdeError> {
        if let (Some(expected), Some(got)) = (self.id, recipe_id)
            && expected != got
        {
            return Err(RtdeError::RecipeMismatch { expected, got });
        }
        decode_fields(self.id.unwrap_or(0), &self.types, payload)
    }

    /// The payload of a data package for these values (the controller's side).
    pub fn encode(&self, values: &[Value]) -> Result<Vec<u8>, RtdeError> {
        encode_fields(self.id.unwrap_or(0), &self.names, &self.types, values)
    }
}

impl InputRecipe {
    /// The payload of an input data package (after the recipe id byte).
    pub fn encode(&self, values: &[Value]) -> Result<Vec<u8>, RtdeError> {
        encode_fields(self.id, &self.names, &self.types, values)
    }

    /// Decodes an input data package (the controller's side).
    pub fn decode(&self, recipe_id: u8, payload: &[u8]) -> Result<Vec<Value>, RtdeError> {
        if recipe_id != self.id {
            return Err(RtdeError::RecipeMismatch { expected: self.id, got: recipe_id });
        }
        decode_fields(self.id, &self.types, payload)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(s: &[&str]) -> Vec<String> {
        s.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn setup_refusals_name_the_variables() {
        let n = names(&["actual_q", "bogus", "input_int_register_24"]);
        let t = [SetupType::Type(RtdeType::Vector6d), SetupType::NotFound, SetupType::InUse];
        let e = accept_types(&n, &t).unwrap_err();
        assert!(matches!(&e, RtdeError::NotFound { names } if names == &["bogus"]), "{e}");
        assert!(e.to_string().contains("bogus"));
        let e = accept_types(&n[..1], &t[..2]).unwrap_err();
        assert!(matches!(e, RtdeError::TypeCount { expected: 1, got: 2 }));
        let e = accept_types(&n[2..], &t[2..]).unwrap_err();
        assert!(matches!(&e, RtdeError::InUse { names } if names == &["input_int_register_24"]));
    }

    #[test]
    fn data_fields_check_types_length_and_recipe() {
        let r = OutputRecipe {
            id: Some(1),
            names: names(&["robot_mode", "speed_scaling"]),
            types: vec![RtdeType::Int32, RtdeType::Double],
            frequency: 125.0,
        };
        let values = [Value::Int32(7), Value::Double(0.5)];
        let payload = r.encode(&values).unwrap();
        assert_eq!(payload.len(), 12);
        assert_eq!(r.decode(Some(1), &payload).unwrap(), values);
        assert!(matches!(r.decode(Some(2), &payload), Err(RtdeError::RecipeMismatch { expected: 1, got: 2 })));
        assert!(matches!(
            r.decode(Some(1), &payload[..11]),
            Err(RtdeError::PayloadLength { expected: 12, got: 11, .. })
        ));
        let e = r.encode(&[Value::Double(7.0), Value::Double(0.5)]).unwrap_err();
        assert!(e.to_string().contains("robot_mode"), "{e}");
        assert!(matches!(r.encode(&values[..1]), Err(RtdeError::ValueCount { expected: 2, got: 1, .. })));
    }
}
