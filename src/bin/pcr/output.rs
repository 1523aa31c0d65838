//! The outputs of one solve under the FMU variable names
//! (`docs/fmu.md`): as a JSON object (single solve) or as one CSV row
//! with FMI structured column names, 1-based (batch mode).

use std::io::Write;

use pcr_fmu::solver::outputs::{self, Kind, OUTPUTS};
use pcr_fmu::{Robot, Solution, SolveError};
use serde::Serialize;
use serde_json::{Map, Value};

use crate::failure::Failure;

/// Name of the last CSV column of a batch, and of the JSON key of a failed
/// solve: why the solve failed (empty in a CSV row that converged).
pub const MESSAGE: &str = "message";

/// The outputs of one solve, laid out as the solver's output table
/// ([`pcr_fmu::solver::outputs`]): JSON keys and CSV columns in its order,
/// then `message`. A failed solve has `converged` false, its `failure`
/// code and `message`, and every other output empty (NaN here, an empty
/// CSV field, `null` in JSON). So are the outputs of the checks that a
/// converged solve did not compute ([`pcr_fmu::solver::Checks`]): `stable`,
/// `stability_margin` and `K` without the stability test,
/// `error_estimate` without the error estimate.
#[derive(Debug, Clone)]
pub struct Outputs {
    /// The flat values of every output (see [`outputs::values`]).
    values: [f64; outputs::LEN],
    /// Why the solve failed (empty if it converged).
    message: String,
    /// Rod centre lines, `[leg][point][xyz]`, m (only on request).
    centerlines: Option<Vec<Vec<[f64; 3]>>>,
}

impl Outputs {
    /// Outputs of a converged solution (`stable` empty if its stability
    /// was not tested).
    pub fn of(sol: &Solution) -> Self {
        let mut values = outputs::values(Ok(sol));
        if sol.quality.stability.is_none() {
            values[outputs::offset("stable")] = f64::NAN;
        }
        Self {
            values,
            message: String::new(),
            centerlines: None,
        }
    }

    /// Outputs of a failed solve: `failure` and `message` say why; every
    /// other output is empty.
    pub fn failed(e: &SolveError) -> Self {
        Self {
            values: outputs::values(Err((e, None))),
            message: e.to_string(),
            centerlines: None,
        }
    }

    /// Add the six rods' centre lines of `sol` (m, world).
    pub fn with_centerlines(mut self, sol: &Solution, robot: &Robot) -> Self {
        let lines = sol.centerlines(robot);
        self.centerlines = Some(
            lines
                .iter()
                .map(|l| l.iter().map(|p| [p.x, p.y, p.z]).collect())
                .collect(),
        );
        self
    }

    /// CSV column names: the element names of every output of `columns`
    /// in table order (`p[1]`.., `f_leg[1,1]`..`f_leg[6,3]`, ...,
    /// `failure`, ...), then `message`.
    pub fn csv_header(columns: &Columns) -> Vec<String> {
        let mut h: Vec<String> = OUTPUTS
            .iter()
            .zip(&columns.pick)
            .filter(|(_, &picked)| picked)
            .flat_map(|(o, _)| (0..o.len()).map(|k| o.element_name(k)))
            .collect();
        h.push(MESSAGE.into());
        h
    }

    /// Append the CSV line (with its newline) matching
    /// [`Outputs::csv_header`] of `columns` to `out`: flags 1 or 0, numbers
    /// that parse back to the same f64 ([`push_number`]), empty fields for
    /// the outputs that are NaN (those of a failed solve, and those of the
    /// checks not computed), the message quoted as the `csv` crate
    /// quotes it. Nothing is allocated for a converged row.
    pub fn write_csv(&self, columns: &Columns, out: &mut Vec<u8>) -> Result<(), Failure> {
        let failed = !self.message.is_empty();
        let mut at = 0;
        for (o, &picked) in OUTPUTS.iter().zip(&columns.pick) {
            if !picked {
                at += o.len();
                continue;
            }
            for &x in &self.values[at..at + o.len()] {
                match o.kind {
                    _ if x.is_nan() => {}
                    Kind::Real => push_number(out, x),
                    Kind::Integer | Kind::Boolean | Kind::Enumeration => {
                        out.extend_from_slice(itoa::Buffer::new().format(x as i64).as_bytes())
                    }
                }
                out.push(b',');
            }
            at += o.len();
        }
        if failed {
            let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
            w.write_record([&self.message])
                .map_err(|e| Failure::Run(format!("formatting a CSV row: {e}")))?;
            let line = w
                .into_inner()
                .map_err(|e| Failure::Run(format!("formatting a CSV row: {e}")))?;
            out.extend_from_slice(&line);
        } else {
            out.push(b'\n');
        }
        Ok(())
    }

    /// The values in the order of [`Outputs::csv_header`] without
    /// `message` (for comparing rows): flags as 1 or 0, NaN where empty.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The JSON object: one key per output in table order (arrays nested
    /// row-major, flags as booleans, NaN as `null`), then `message` for a
    /// failed solve and `centerlines` when asked for.
    pub fn json(&self) -> Value {
        let mut m = Map::new();
        let mut at = 0;
        for o in OUTPUTS {
            let xs = &self.values[at..at + o.len()];
            let scalar = |x: f64| match o.kind {
                _ if x.is_nan() => Value::Null,
                Kind::Real => Value::from(x + 0.0),
                Kind::Integer | Kind::Enumeration => Value::from(x as i64),
                Kind::Boolean => Value::Bool(x != 0.0),
            };
            let value = match o.dims {
                [] => scalar(xs[0]),
                [_] => xs.iter().map(|&x| scalar(x)).collect(),
                [_, n] => xs
                    .chunks(*n)
                    .map(|row| Value::Array(row.iter().map(|&x| scalar(x)).collect()))
                    .collect(),
                _ => unreachable!("outputs have at most two dimensions"),
            };
            m.insert(o.name.into(), value);
            at += o.len();
        }
        if !self.message.is_empty() {
            m.insert(MESSAGE.into(), Value::from(self.message.clone()));
        }
        if let Some(c) = &self.centerlines {
            m.insert("centerlines".into(), serde_json::json!(c));
        }
        Value::Object(m)
    }
}

/// The outputs of the table for `--help`: name, shape and meaning, one
/// line each.
pub fn help_table() -> String {
    let mut s = String::new();
    for o in OUTPUTS {
        let dims: String = o.dims.iter().map(|d| format!("[{d}]")).collect();
        let unit = o.unit.map(|u| format!(", {u}")).unwrap_or_default();
        s.push_str(&format!("  {}{dims}{unit}: {}\n", o.name, o.description));
    }
    s
}

/// Write `line` and a newline to stdout.
pub fn print_line(line: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{line}").and_then(|()| stdout.flush())?;
    Ok(())
}

/// Write `value` to stdout as one line of JSON (or pretty-printed).
pub fn print_json<T: Serialize>(value: &T, pretty: bool) -> Result<(), Failure> {
    let json = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    }
    .map_err(|e| Failure::Run(format!("serialising the output: {e}")))?;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{json}").and_then(|()| stdout.flush())?;
    Ok(())
}

/// The warnings of a converged solution for stderr: unstable, branch
/// changed, motor limits (none if all is well).
pub fn warnings(limits: &[(f64, f64); 6], sol: &Solution) -> Vec<String> {
    let mut w = Vec::new();
    if let Some(st) = sol.quality.stability.filter(|s| !s.stable) {
        let rods: Vec<String> = st
            .conjugate_points
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.map(|s| format!("rod {} at s = {s:.4} m", i + 1)))
            .collect();
        let rods = if rods.is_empty() {
            String::new()
        } else {
            format!(" (conjugate points: {})", rods.join(", "))
        };
        w.push(format!(
            "unstable equilibrium with the motors held: stability margin {:.4} N/m{rods}",
            st.margin
        ));
    }
    if sol.quality.branch_changed {
        w.push(
            "the solve did not continue the previous solution's branch (cold restart or jump)"
                .into(),
        );
    }
    if !sol
        .q
        .iter()
        .zip(limits)
        .all(|(q, (lo, hi))| (lo..=hi).contains(&q))
    {
        w.push(format!(
            "actuator coordinates {:?} outside the legs' limits {limits:?}",
            sol.q
        ));
    }
    w
}

/// Which outputs a batch writes (`--columns`; all by default): one flag
/// per row of the output table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Columns {
    pick: Vec<bool>,
}

impl Columns {
    /// Every output.
    pub fn all() -> Self {
        Self {
            pick: vec![true; OUTPUTS.len()],
        }
    }

    /// The outputs named in `list`, comma-separated (`q,tau,stable`); the
    /// CSV keeps the table's order whatever the order of the list. The
    /// last column, [`MESSAGE`], may be named too: it is always written.
    pub fn parse(list: &str) -> Result<Self, String> {
        let mut pick = vec![false; OUTPUTS.len()];
        for name in list.split(',').map(str::trim) {
            if name == MESSAGE {
                continue;
            }
            let Some(i) = OUTPUTS.iter().position(|o| o.name == name) else {
                let names: Vec<&str> = OUTPUTS.iter().map(|o| o.name).collect();
                return Err(format!(
                    "--columns: no output `{name}` (outputs: {}, and {MESSAGE}, always written)",
                    names.join(", ")
                ));
            };
            pick[i] = true;
        }
        Ok(Self { pick })
    }
}

/// Shortest round-trip decimal of `x` ([`push_number`]).
pub fn number(x: f64) -> String {
    let mut out = Vec::with_capacity(24);
    push_number(&mut out, x);
    String::from_utf8(out).expect("ASCII digits")
}

/// Append the shortest round-trip decimal of `x` to `out`: plain for
/// `1e-5 <= |x| < 1e16` (`0.25`, `3`, no `.0` on whole numbers), exponent
/// form otherwise (`1.5e-7`, `2e20`), `0` for ±0, `NaN`, `inf`, `-inf`.
/// The digits are Ryū's (`ryu`): as short as Rust's `{}` and `{:e}` and
/// the same text, but for the rare number halfway between two shortest
/// decimals, which the two round differently (both parse back to `x`).
pub fn push_number(out: &mut Vec<u8>, x: f64) {
    let x = x + 0.0; // -0 -> 0
    if !x.is_finite() {
        out.extend_from_slice(x.to_string().as_bytes());
        return;
    }
    // Written in place: a copy from a buffer of Ryū's costs a call to
    // `memcpy` per number.
    out.reserve(RYU_MAX_LEN);
    let start = out.len();
    // SAFETY: `reserve` leaves at least `RYU_MAX_LEN` bytes of spare
    // capacity after `start`, all that `format64` writes for a finite `x`
    // (its docs), and it initialises the `n` bytes it reports, ASCII.
    unsafe {
        let n = ryu::raw::format64(x, out.as_mut_ptr().add(start));
        out.set_len(start + n);
    }
    if out[start..].ends_with(b".0") {
        out.truncate(out.len() - 2);
    }
}

/// The most bytes Ryū writes for one `f64` (`ryu::raw::format64`).
const RYU_MAX_LEN: usize = 24;

#[cfg(test)]
mod tests {
    use super::*;
    use pcr_fmu::solver::FAILURES;

    /// The fields of the CSV line of `out`.
    fn record(out: &Outputs) -> Vec<String> {
        let mut line = Vec::new();
        out.write_csv(&Columns::all(), &mut line).unwrap();
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line.as_slice());
        let rec = r.records().next().unwrap().unwrap();
        rec.iter().map(str::to_string).collect()
    }

    #[test]
    fn header_and_record_have_the_same_width() {
        let out = Outputs::failed(&SolveError::NoSolution);
        let h = Outputs::csv_header(&Columns::all());
        assert_eq!(h.len(), outputs::LEN + 1);
        assert_eq!(record(&out).len(), h.len());
        assert_eq!(h[outputs::offset("f_leg") + 2], "f_leg[1,3]");
        assert_eq!(h.last().map(String::as_str), Some("message"));
    }

    #[test]
    fn a_failed_record_is_empty_but_for_its_failure() {
        let e = SolveError::Fold { fraction: 0.25 };
        let out = Outputs::failed(&e);
        let h = Outputs::csv_header(&Columns::all());
        let r = record(&out);
        for (name, field) in h.iter().zip(&r) {
            match name.as_str() {
                "converged" => assert_eq!(field, "0"),
                "failure" => assert_eq!(field, &FAILURES[2].code.to_string()),
                "message" => assert!(field.contains("folds back"), "{field}"),
                _ => assert!(field.is_empty(), "{name} = {field}"),
            }
        }
        let json = out.json();
        assert_eq!(json["stable"], Value::Null);
        assert_eq!(json["failure"], Value::from(2));
        assert_eq!(json["converged"], Value::Bool(false));
    }

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            1.0,
            -0.48785652,
            1e-12,
            3.5e-7,
            1e20,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x, "{}", number(x));
        }
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(3.0), "3");
        assert_eq!(number(-1.5e-7), "-1.5e-7");
    }

    #[test]
    fn columns_pick_outputs_in_table_order() {
        let c = Columns::parse("stable, q").unwrap();
        let h = Outputs::csv_header(&c);
        let q: Vec<String> = (1..=6).map(|k| format!("q[{k}]")).collect();
        assert_eq!(h[..6], q[..]);
        assert_eq!(h[6..], ["stable".to_string(), "message".to_string()]);
        let out = Outputs::failed(&SolveError::NoSolution);
        let mut line = Vec::new();
        out.write_csv(&c, &mut line).unwrap();
        let text = String::from_utf8(line).unwrap();
        assert_eq!(text.matches(',').count(), h.len() - 1, "{text}");
        assert_eq!(Columns::parse("stable,q,message"), Ok(c.clone()));
        let only = Columns::parse("message").unwrap();
        assert_eq!(Outputs::csv_header(&only), [MESSAGE.to_string()]);
        let e = Columns::parse("q,nope").unwrap_err();
        assert!(e.contains("`nope`") && e.contains("stable"), "{e}");
        let every: Vec<&str> = OUTPUTS.iter().map(|o| o.name).collect();
        assert_eq!(Columns::parse(&every.join(",")), Ok(Columns::all()));
    }

    /// The text of Rust's formatting: `{}` for 1e-5 <= |x| < 1e16, `{:e}`
    /// otherwise.
    fn std_number(x: f64) -> String {
        let x = x + 0.0;
        let a = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    /// `number(x)` parses back to `x` and is Rust's text, or as long as it
    /// and in the same form where the last digit is a tie.
    fn check_number(x: f64) -> Result<(), proptest::test_runner::TestCaseError> {
        let (ours, std) = (number(x), std_number(x));
        if x.is_nan() {
            proptest::prop_assert_eq!(ours, "NaN");
            return Ok(());
        }
        proptest::prop_assert_eq!(ours.parse::<f64>().unwrap(), x + 0.0, "{}", ours);
        if ours != std {
            proptest::prop_assert_eq!(ours.len(), std.len(), "{} vs {}", ours, std);
            proptest::prop_assert_eq!(ours.contains('e'), std.contains('e'));
        }
        Ok(())
    }

    proptest::proptest! {
        #[test]
        fn numbers_are_rusts_text(bits in proptest::num::u64::ANY) {
            check_number(f64::from_bits(bits))?;
        }

        #[test]
        fn numbers_of_everyday_size_are_rusts_text(x in -1e3f64..1e3, e in -20i32..20) {
            check_number(x * 10f64.powi(e))?;
        }
    }

    #[test]
    fn a_tie_is_rounded_by_ryu() {
        let x = 7_889_412_596_115_418.0 / 8.0; // 986176574514427.25, exactly
        assert_eq!(number(x), "986176574514427.2");
        assert_eq!(std_number(x), "986176574514427.3");
    }
}
