//! The examples `style fit` learns from: one JSON object a line, an ESV
//! with what was shown for it in one of three forms.
//!
//! ```json
//! {"esv": {"happiness": 0.8}, "fmcv": {"zygomatic_major": 0.71, "jaw": 0.2}}
//! {"esv": {"anger": 0.6}, "au": {"AU4": 0.5, "AU23": 0.4}}
//! {"esv": {"surprise": 0.9}, "arkit": {"browInnerUp": 0.7, "jawOpen": 0.4}}
//! ```
//!
//! Only the values given count; each is a number in `[0, 1]`.

use expression::style::fit::{Example, Shown};
use serde_json::Value;

use super::{bad, cut, esv, field_error, json, object, unit_json, FieldError, Unit};

/// One example line.
pub fn example(text: &[u8]) -> Result<Example, FieldError> {
    let v = json(text)?;
    let map = object(&v)?;
    if let Some(k) = map
        .keys()
        .find(|k| !matches!(k.as_str(), "esv" | "fmcv" | "au" | "arkit"))
    {
        return Err(field_error(
            k,
            bad("unknown member; an example has `esv` and one of `fmcv`, `au`, `arkit`".into()),
        ));
    }
    let e = map.get("esv").ok_or_else(|| {
        field_error(
            "esv",
            bad("missing: an example needs the ESV it shows, e.g. {\"happiness\": 0.8}".into()),
        )
    })?;
    let e = esv(e).map_err(|x| FieldError {
        field: Some(format!(
            "esv{}",
            x.field.map_or(String::new(), |f| format!(".{f}"))
        )),
        message: x.message,
    })?;
    let forms: Vec<&str> = ["fmcv", "au", "arkit"]
        .into_iter()
        .filter(|k| map.contains_key(*k))
        .collect();
    let form = match forms.as_slice() {
        [one] => *one,
        [] => {
            return Err(field_error(
                "fmcv",
                bad("missing: give what was shown as `fmcv`, `au` or `arkit`".into()),
            ))
        }
        _ => {
            return Err(field_error(
                forms[1],
                bad(format!(
                    "give one of `fmcv`, `au`, `arkit`, not {}",
                    forms.join(" and ")
                )),
            ))
        }
    };
    let Value::Object(values) = &map[form] else {
        return Err(field_error(
            form,
            bad(format!(
                "expected an object of names and values, found {}",
                cut(&map[form].to_string())
            )),
        ));
    };
    let mut pairs = Vec::new();
    for (k, x) in values {
        let field = format!("{form}.{k}");
        let value = unit_json(x, Unit::Contraction).map_err(|e| field_error(&field, e))?;
        let index = match form {
            "fmcv" => k.parse::<expression::Muscle>().ok().map(|m| m.index()),
            "au" => expression::ACTION_UNITS.iter().position(|a| a == k),
            _ => expression::ARKIT.iter().position(|a| a == k),
        };
        let Some(index) = index else {
            let known = match form {
                "fmcv" => {
                    "a muscle such as zygomatic_major (`fuzzyface fmcv` names them)".to_string()
                }
                "au" => format!("one of {}", expression::ACTION_UNITS.join(", ")),
                _ => "one of the 52 ARKit names such as mouthSmileLeft".to_string(),
            };
            return Err(field_error(
                &field,
                bad(format!("unknown name; expected {known}")),
            ));
        };
        pairs.push((index, value));
    }
    let shown = match form {
        "fmcv" => Shown::Fmcv(
            pairs
                .into_iter()
                .map(|(i, v)| (expression::Muscle::ALL[i], v))
                .collect(),
        ),
        "au" => Shown::Au(pairs),
        _ => Shown::Arkit(pairs),
    };
    Ok(Example { esv: e, shown })
}

/// An ESV object that names an emotion beyond the six
/// (`{"pain": 0.7, "anger": 0.3}`) as the set's [`expression::Felt`]:
/// `None` when it names none (it is an ESV or muscle object, or wrong in
/// its own way), else the felt state or why not.
pub fn declared(
    set: &expression::EmotionSet,
    v: &Value,
) -> Option<Result<expression::Felt, String>> {
    let map = v.as_object()?;
    if !map
        .keys()
        .any(|k| set.declared.iter().any(|d| d.name == *k))
    {
        return None;
    }
    let mut pairs = Vec::new();
    for (k, x) in map {
        let Some(x) = x.as_f64() else {
            return Some(Err(format!(
                "field `{}`: expected a number in [0, 1]",
                cut(k)
            )));
        };
        pairs.push((k.clone(), x));
    }
    Some(set.felt(&pairs))
}
