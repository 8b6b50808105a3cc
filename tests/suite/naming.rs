//! The naming rule of the README ("One name per quantity"): a flag that sets a
//! scenario field is that field's TOML name in kebab case, units included —
//! `--LEAF` for `SECTION.LEAF`, or `--SECTION-LEAF` where the leaf alone would be
//! unclear (`--fbl-epsilon` for `fbl.epsilon`). The test walks clap's command tree:
//! each flag whose help names a scenario field it sets ("overrides F" / "axis F")
//! must name exactly the field the rule derives from the flag, and the outputs use
//! one name per quantity.

use std::collections::BTreeSet;
use uavsec::scenario::Scenario;
use uavsec::sweep::{OPTIONAL_FIELDS, scenario_table};

/// Every dotted TOML name of the scenario (tables flattened, optional fields added).
fn scenario_fields() -> BTreeSet<String> {
    fn walk(prefix: &str, t: &toml::Table, out: &mut BTreeSet<String>) {
        for (k, v) in t {
            let name = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(inner) => walk(&name, inner, out),
                _ => {
                    out.insert(name);
                }
            }
        }
    }
    let mut out = BTreeSet::new();
    walk("", &scenario_table(&Scenario::default()).unwrap(), &mut out);
    out.extend(OPTIONAL_FIELDS.iter().map(|f| f.name.to_string()));
    out
}

/// The scenario fields the rule derives from `--flag`; a repeatable flag names
/// one element of a list field, so its name is the field's in the singular
/// (`--monitor` for `simulation.monitors`).
fn fields_by_rule(flag: &str, repeatable: bool, fields: &BTreeSet<String>) -> Vec<String> {
    let snake = flag.replace('-', "_");
    let snake = if repeatable { snake + "s" } else { snake };
    fields
        .iter()
        .filter(|f| {
            let (section, leaf) = f.rsplit_once('.').unwrap_or(("", f));
            leaf == snake || format!("{}_{leaf}", section.replace('.', "_")) == snake
        })
        .cloned()
        .collect()
}

/// The field a flag's help says it sets, if any ("overrides F", "sets F", "axis F").
fn field_in_help(help: &str, fields: &BTreeSet<String>) -> Option<String> {
    let lower = help.to_lowercase();
    ["overrides ", "sets ", "axis "].iter().find_map(|key| {
        lower.match_indices(key).find_map(|(at, _)| {
            let word: String = help[at + key.len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.')
                .collect();
            let word = word.trim_end_matches('.').to_string();
            fields.contains(&word).then_some(word)
        })
    })
}

/// (subcommand, flag, help, repeatable) of every long flag of every subcommand.
fn flags() -> Vec<(String, String, String, bool)> {
    let cmd = uavsec::cli::command();
    let mut out = Vec::new();
    for sub in cmd.get_subcommands() {
        for arg in sub.get_arguments() {
            if let Some(long) = arg.get_long() {
                let help = arg
                    .get_long_help()
                    .or(arg.get_help())
                    .map(|h| h.to_string());
                out.push((
                    sub.get_name().to_string(),
                    long.to_string(),
                    help.unwrap_or_default(),
                    matches!(arg.get_action(), clap::ArgAction::Append),
                ));
            }
        }
    }
    out
}

#[test]
fn every_flag_that_sets_a_scenario_field_is_named_by_the_rule() {
    let fields = scenario_fields();
    let mut checked = 0;
    let mut bad = Vec::new();
    for (sub, flag, help, repeatable) in flags() {
        let by_rule = fields_by_rule(&flag, repeatable, &fields);
        let said = field_in_help(&help, &fields);
        match (&said, by_rule.as_slice()) {
            (None, []) => {}
            (Some(f), [g]) if f == g => checked += 1,
            _ => bad.push(format!(
                "{sub} --{flag}: help names {said:?}, the rule derives {by_rule:?}"
            )),
        }
    }
    assert!(
        bad.is_empty(),
        "flags against the naming rule:\n{}",
        bad.join("\n")
    );
    // the scenario flags of solve, simulate, validate and sweep
    assert!(
        checked >= 50,
        "only {checked} flags checked: the walk or the help texts changed"
    );
}

#[test]
fn sweep_takes_the_impairment_flags_of_simulate_and_validate() {
    let all = flags();
    let of = |c: &str| -> BTreeSet<String> {
        all.iter()
            .filter(|(s, _, h, _)| s == c && field_in_help(h, &scenario_fields()).is_some())
            .map(|(_, f, _, _)| f.clone())
            .collect()
    };
    let (sim, val, sweep) = (of("simulate"), of("validate"), of("sweep"));
    assert_eq!(sim, val);
    let missing: Vec<_> = sim.difference(&sweep).collect();
    assert!(missing.is_empty(), "sweep lacks {missing:?}");
}

#[test]
fn the_old_flag_names_are_hidden_aliases_for_one_release() {
    let cmd = uavsec::cli::command();
    for (sub, new, old) in [
        ("solve", "duration-s", "duration"),
        ("simulate", "duration-s", "duration"),
        ("sweep", "duration-s", "duration"),
        ("simulate", "eve-true-xy-m", "eve-true-xy"),
        ("validate", "eve-true-xy-m", "eve-true-xy"),
    ] {
        let s = cmd.find_subcommand(sub).unwrap();
        let a = s
            .get_arguments()
            .find(|a| a.get_long() == Some(new))
            .unwrap();
        let hidden: Vec<&str> = a.get_all_aliases().unwrap_or_default();
        let visible: Vec<&str> = a.get_visible_aliases().unwrap_or_default();
        assert!(
            hidden.contains(&old) && !visible.contains(&old),
            "{sub} --{new}: {hidden:?}"
        );
    }
}

#[test]
fn the_outputs_use_one_name_per_quantity() {
    let slot: BTreeSet<&str> = uavsec::sim::SLOT_METRICS.iter().map(|m| m.name).collect();
    let report: BTreeSet<&str> = uavsec::sim::REPORT_METRICS.iter().map(|m| m.name).collect();
    for old in slot.iter().chain(&report) {
        assert!(
            !old.ends_with("_theory"),
            "{old}: analytic values end in _analytic"
        );
    }
    assert!(report.contains("asr_ideal") && slot.contains("rsec_ideal"));
    let sc = Scenario::default();
    let sys = sc.system().unwrap();
    let sol = uavsec::solver::solve_scheme(
        &sys,
        uavsec::solver::Scheme::Anera,
        (&sc.solver).try_into().unwrap(),
    );
    let v = uavsec::cli::solution_json(&sol, 0.0, false);
    for key in [
        "asr_ideal",
        "stop_reason",
        "trajectory_fallbacks",
        "power_failures",
        "restarts",
    ] {
        assert!(v.get(key).is_some(), "solve --json lacks {key}: {v}");
    }
    for old in ["asr_nominal", "stop"] {
        assert!(v.get(old).is_none(), "solve --json still has {old}");
    }
}
