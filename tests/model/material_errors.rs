//! A malformed or inconsistent material file gets an error naming the field and the reason.

use madlot::Material;
use madlot::core::material::MaterialError;

fn cord_json() -> serde_json::Value {
    serde_json::from_str(madlot::core::material::BUILTIN[0].1).unwrap()
}

fn error_of(v: &serde_json::Value) -> String {
    match Material::from_json(&v.to_string(), "test.json") {
        Ok(_) => panic!("accepted an invalid material"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn builtins_load_and_unknown_names_are_refused() {
    for n in ["cord", "warp", "fill"] {
        assert_eq!(Material::builtin(n).unwrap().name, n);
    }
    let e = Material::load("nylon-rope").unwrap_err();
    assert!(matches!(e, MaterialError::Unknown(_)), "{e}");
    assert!(e.to_string().contains("nylon-rope"));
    // a file name that is not there: "not found", with where it was looked for
    let missing = Material::load("nosuch.json").unwrap_err();
    assert!(matches!(missing, MaterialError::NotFound { .. }), "{missing}");
    assert_eq!(
        missing.to_string(),
        "material file `nosuch.json` not found (looked for nosuch.json)"
    );
}

#[test]
fn wrong_array_length_names_the_field() {
    let mut v = cord_json();
    v["loading"]["values"].as_array_mut().unwrap().pop();
    let e = error_of(&v);
    assert!(e.contains("loading.values") && e.contains("wrong array length"), "{e}");

    let mut v = cord_json();
    v["creep"]["rates"][1].as_array_mut().unwrap().push(0.1.into());
    let e = error_of(&v);
    assert!(e.contains("creep.rates[1]") && e.contains("needs 6"), "{e}");

    let mut v = cord_json();
    v["unloading"]["coefficients"].as_array_mut().unwrap().pop();
    let e = error_of(&v);
    assert!(e.contains("unloading.coefficients"), "{e}");
}

#[test]
fn knots_not_increasing_names_the_field() {
    let mut v = cord_json();
    v["loading"]["knots"][3] = 0.05.into();
    let e = error_of(&v);
    assert!(e.contains("loading.knots") && e.contains("not increasing"), "{e}");
    let mut v = cord_json();
    v["creep"]["times"][2] = 0.2.into();
    let e = error_of(&v);
    assert!(e.contains("creep.times") && e.contains("not increasing"), "{e}");
}

#[test]
fn missing_field_and_wrong_type_are_named() {
    let mut v = cord_json();
    v.as_object_mut().unwrap().remove("ratio");
    let e = error_of(&v);
    assert!(e.contains("missing field `ratio`") && e.contains("test.json"), "{e}");
    let mut v = cord_json();
    v["strain_rate_limit"] = "fast".into();
    let e = error_of(&v);
    assert!(e.contains("invalid type"), "{e}");
    let mut v = cord_json();
    v["damping"]["law"] = "quadratic".into();
    let e = error_of(&v);
    assert!(e.contains("quadratic"), "{e}");
}

#[test]
fn nan_and_out_of_range_values_are_refused() {
    // JSON has no NaN literal: a file holding one is not JSON at all.
    let text = madlot::core::material::BUILTIN[0]
        .1
        .replace("\"strain_rate_limit\": 7.0", "\"strain_rate_limit\": NaN");
    let e = Material::from_json(&text, "nan.json").unwrap_err().to_string();
    assert!(e.contains("nan.json") && e.contains("not valid material JSON"), "{e}");
    // A number too large for f64 parses as infinity in some readers; serde_json refuses it.
    let text = madlot::core::material::BUILTIN[0]
        .1
        .replace("\"strain_rate_limit\": 7.0", "\"strain_rate_limit\": 1e999");
    assert!(Material::from_json(&text, "inf.json").is_err());
    let mut v = cord_json();
    v["residual_strain"]["relaxation_time"] = 0.0.into();
    let e = error_of(&v);
    assert!(
        e.contains("residual_strain.relaxation_time") && e.contains("positive"),
        "{e}"
    );
    let mut v = cord_json();
    v["format"] = "madlot-material/9".into();
    assert!(error_of(&v).contains("format"));
    let mut v = cord_json();
    v["extra_field"] = 1.into();
    assert!(error_of(&v).contains("unknown field"));
}

#[test]
fn a_file_on_disk_round_trips_and_a_missing_file_is_named() {
    let dir = std::env::temp_dir().join(format!("madlot-mat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("mine.json");
    let m = Material::builtin("warp").unwrap();
    std::fs::write(&p, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    assert_eq!(Material::load(p.to_str().unwrap()).unwrap(), m);
    std::fs::write(&p, "{ \"format\": ").unwrap();
    let e = Material::load(p.to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("mine.json") && e.contains("line 1"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn extension_parameters_are_checked() {
    let mut v = cord_json();
    v["extensions"] = serde_json::json!({ "hump_not_repeated": { "blend": 1.5 } });
    let e = error_of(&v);
    assert!(
        e.contains("extensions.hump_not_repeated.blend") && e.contains("between 0 and 1"),
        "{e}"
    );
    let mut v = cord_json();
    v["extensions"] = serde_json::json!({ "relaxation_time": { "seconds": 0.0 } });
    assert!(error_of(&v).contains("extensions.relaxation_time.seconds"));
    let mut v = cord_json();
    v["extensions"] = serde_json::json!({ "reload_stifening": { "exponent": 1.2 } });
    assert!(
        error_of(&v).contains("unknown field"),
        "a misspelt extension is refused"
    );
    // a valid block loads, and with no block the material is the report's
    let mut v = cord_json();
    v["extensions"] = serde_json::json!({ "damping_scale": { "factor": 1.2 } });
    let m = Material::from_json(&v.to_string(), "ext.json").unwrap();
    assert_eq!(m.extensions.damping_scale.as_ref().unwrap().factor, 1.2);
    assert!(Material::builtin("cord").unwrap().extensions.is_empty());
}

/// The physics checks: every built-in material passes every one.
#[test]
fn builtins_pass_every_physics_check() {
    for n in ["cord", "warp", "fill"] {
        let m = Material::builtin(n).unwrap();
        let checks = m.physics();
        assert!(checks.len() >= 6, "{n}: {checks:?}");
        for c in checks {
            assert!(c.passed, "{n}: {} ({}): {}", c.rule, c.field, c.detail);
        }
    }
}

/// Hand-edited nonsense that parses: each is refused, naming the field and what was found.
#[test]
fn physically_wrong_materials_are_refused_with_the_field() {
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = cord_json();
        f(&mut v);
        error_of(&v)
    };
    // an ordinate a million: the pieces no longer meet at the knots
    let e = edit(&|v| v["loading"]["values"][2] = 1e6.into());
    assert!(e.contains("loading.knots[") && e.contains("meets the next"), "{e}");
    // one coefficient at 1e7
    let e = edit(&|v| v["loading"]["coefficients"][1][0] = 1e7.into());
    assert!(e.contains("loading.knots[") && e.contains("misses"), "{e}");
    // a negative creep rate
    let e = edit(&|v| v["creep"]["rates"][1][2] = (-0.01).into());
    assert!(e.contains("creep.rates[1][2]") && e.contains("-0.01"), "{e}");
    // a breaking strength far from where the loading spline ends (251 lbf)
    let e = edit(&|v| v["breaking_strength"] = 40000.0.into());
    assert!(e.contains("loading.values") && e.contains("breaking strength"), "{e}");
    // residual-strain bounds swapped on the warp (whose bounds differ)
    let mut w: serde_json::Value = serde_json::from_str(madlot::core::material::BUILTIN[1].1).unwrap();
    let up = w["residual_strain"]["upper"].clone();
    w["residual_strain"]["upper"] = w["residual_strain"]["lower"].clone();
    w["residual_strain"]["lower"] = up;
    let e = error_of(&w);
    assert!(e.contains("residual_strain") && e.contains("below lower"), "{e}");
}

/// A loading spline that falls: the last piece turned down steeply.
#[test]
fn a_falling_loading_spline_is_refused() {
    let m = Material::builtin("cord").unwrap();
    let mut c = m.clone();
    let n = c.loading.coefficients.len();
    // keep the joins (the last piece's start) but bend its end down
    c.loading.coefficients[n - 1][2] = -1e8;
    let check = c.physics().into_iter().find(|k| k.rule.contains("increasing")).unwrap();
    assert!(!check.passed, "{check:?}");
    assert!(check.detail.contains("running maximum"), "{}", check.detail);
}
