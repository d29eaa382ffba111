//! Writing identified rows into a ship file's turning table, in place.
//!
//! Only the `rudder:` list of the loading condition whose draught the
//! recording was made at changes; every other line of the file — comments
//! included — is kept byte for byte, and so are the rows of the list that
//! were not identified (with the comments above them). A changed or new row
//! is one flow mapping on one line, under a comment naming its source. The
//! identified parameters are converted to the table's reference speed by
//! Nomoto's scaling (aω ∝ V, T ∝ 1/V), as the planner reads the table. The
//! edited text is parsed back and must give exactly the intended ship file
//! and pass the ship file's own validation, or nothing is written.

use crate::ship::{LoadingCondition, Ship, ShipError, ShipFile, TurningEntry};
use crate::turn::TurnModel;
use usv_navmath::units::knots_to_mps;

/// One identified row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentifiedRow {
    /// Rudder angle \[rad\], > 0.
    pub rudder_rad: f64,
    /// The model at `speed_mps`.
    pub model: TurnModel,
    pub speed_mps: f64,
    /// Measured turning circle (advance, transfer, tactical diameter) \[m\].
    pub circle_m: Option<(f64, f64, f64)>,
    /// For the comment above the row, e.g. "2 turns, second order".
    pub how: &'static str,
}

/// The edited file.
#[derive(Debug, Clone, PartialEq)]
pub struct TableUpdate {
    /// `loaded` or `ballast`.
    pub condition: &'static str,
    pub text: String,
    /// What changed, for people.
    pub changes: Vec<String>,
}

/// Four significant digits: what the tables carry, and enough for the model.
fn round4(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = 3 - x.abs().log10().floor() as i32;
    let p = 10f64.powi(e);
    (x * p).round() / p
}

fn fmt(x: f64) -> String {
    // Display is the shortest text that parses back to the same f64.
    format!("{x}")
}

fn row_text(e: &TurningEntry) -> String {
    let mut parts = vec![format!("rudder_deg: {}", fmt(e.rudder_deg))];
    for (k, v) in [
        ("a_omega_deg_s", e.a_omega_deg_s),
        ("t1_s", e.t1_s),
        ("t2_s", e.t2_s),
        ("advance_m", e.advance_m),
        ("transfer_m", e.transfer_m),
        ("tactical_diameter_m", e.tactical_diameter_m),
    ] {
        if let Some(v) = v {
            parts.push(format!("{k}: {}", fmt(v)));
        }
    }
    format!("- {{ {} }}", parts.join(", "))
}

fn indent_of(line: &str) -> usize {
    line.len() - line.trim_start().len()
}

fn is_key(line: &str, key: &str) -> bool {
    let t = line.trim_start();
    t.strip_prefix(key)
        .and_then(|r| r.strip_prefix(':'))
        .is_some_and(|r| r.trim().is_empty() || r.trim_start().starts_with('#'))
}

fn is_blank_or_comment(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#')
}

/// Lines of the `rudder:` list of `condition.turning`: the first item line
/// and one past the last item line, the items' indentation, and each item as
/// (first line of its leading comments, first line, one past its last line).
struct ListPlace {
    indent: usize,
    items: Vec<(usize, usize, usize)>,
}

fn find_list(lines: &[&str], condition: &str) -> Option<ListPlace> {
    let top = lines.iter().position(|l| indent_of(l) == 0 && is_key(l, condition))?;
    let block_end = (top + 1..lines.len())
        .find(|&i| !is_blank_or_comment(lines[i]) && indent_of(lines[i]) == 0)
        .unwrap_or(lines.len());
    let turning = (top + 1..block_end).find(|&i| indent_of(lines[i]) > 0 && is_key(lines[i], "turning"))?;
    let ti = indent_of(lines[turning]);
    let turning_end = (turning + 1..block_end)
        .find(|&i| !is_blank_or_comment(lines[i]) && indent_of(lines[i]) <= ti)
        .unwrap_or(block_end);
    let rudder = (turning + 1..turning_end).find(|&i| indent_of(lines[i]) > ti && is_key(lines[i], "rudder"))?;
    let ri = indent_of(lines[rudder]);
    let first = (rudder + 1..turning_end).find(|&i| !is_blank_or_comment(lines[i]))?;
    let indent = indent_of(lines[first]);
    if indent < ri || !lines[first].trim_start().starts_with("- ") {
        return None;
    }
    let mut items = Vec::new();
    let mut pending_comments: Option<usize> = None;
    let mut i = first;
    while i < turning_end {
        let l = lines[i];
        if is_blank_or_comment(l) {
            pending_comments.get_or_insert(i);
            i += 1;
            continue;
        }
        if indent_of(l) == indent && l.trim_start().starts_with("- ") {
            let start = i;
            i += 1;
            while i < turning_end && !is_blank_or_comment(lines[i]) && indent_of(lines[i]) > indent {
                i += 1;
            }
            items.push((pending_comments.take().unwrap_or(start), start, i));
            continue;
        }
        break;
    }
    if items.is_empty() {
        return None;
    }
    Some(ListPlace { indent, items })
}

/// The loading condition recorded at `draught_m`: within 0.05 m or a tenth
/// of the loaded–ballast difference of one of them.
fn pick(raw: &ShipFile, draught_m: f64, file: &str) -> Result<&'static str, ShipError> {
    let (tl, tb) = (raw.loaded.draught_m, raw.ballast.draught_m);
    let tol = (0.1 * (tl - tb).abs()).max(0.05);
    if (draught_m - tl).abs() <= tol {
        Ok("loaded")
    } else if (draught_m - tb).abs() <= tol {
        Ok("ballast")
    } else {
        Err(ShipError::Invalid {
            file: file.to_owned(),
            field: "draught".into(),
            reason: format!(
                "recorded at {draught_m} m, which is neither the loaded draught {tl} m nor the ballast draught {tb} m \
                 (±{tol:.2} m): the ship file has turning tables for those two only, and a table recorded in between \
                 would be read as one of them. Record at one of them, or edit the file by hand"
            ),
        })
    }
}

/// Merges `rows` into the turning table of the condition at `draught_m` in
/// the ship file `text` (named `file` in messages); `source` goes into the
/// comment above each changed row.
pub fn update_turning_table(
    text: &str,
    file: &str,
    draught_m: f64,
    rows: &[IdentifiedRow],
    source: &str,
) -> Result<TableUpdate, ShipError> {
    let ship = Ship::from_yaml(text, file)?;
    let raw = ship.raw.clone();
    let condition = pick(&raw, draught_m, file)?;
    let bad =
        |reason: String| ShipError::Invalid { file: file.to_owned(), field: format!("{condition}.turning"), reason };
    if rows.is_empty() {
        return Err(bad("no identified rows to write".into()));
    }
    let cond: &LoadingCondition = if condition == "loaded" { &raw.loaded } else { &raw.ballast };
    let v_ref_kn = cond.turning.reference_speed_kn;
    let v_ref = knots_to_mps(v_ref_kn);
    let mut changes = Vec::new();
    let mut entries = cond.turning.rudder.clone();
    // Index in `entries` → the new row replaces / is inserted there.
    let mut changed: Vec<f64> = Vec::new();
    for r in rows {
        let deg = round4(r.rudder_rad.to_degrees());
        let m = r.model.at_speed(r.speed_mps, v_ref);
        let new = |old: Option<&TurningEntry>| TurningEntry {
            rudder_deg: deg,
            a_omega_deg_s: Some(round4(m.a_omega_rad_s.to_degrees())),
            t1_s: Some(round4(m.t1_s)),
            t2_s: Some(round4(m.t2_s)),
            advance_m: r.circle_m.map(|c| round4(c.0)).or(old.and_then(|o| o.advance_m)),
            transfer_m: r.circle_m.map(|c| round4(c.1)).or(old.and_then(|o| o.transfer_m)),
            tactical_diameter_m: r.circle_m.map(|c| round4(c.2)).or(old.and_then(|o| o.tactical_diameter_m)),
        };
        let speed_note = if (r.speed_mps / v_ref - 1.0).abs() > 0.3 {
            format!(
                " (recorded at {:.1} kn, {:.0} % from the table's {v_ref_kn} kn: the speed scaling is stretched)",
                usv_navmath::units::mps_to_knots(r.speed_mps),
                100.0 * (r.speed_mps / v_ref - 1.0).abs()
            )
        } else {
            String::new()
        };
        match entries.iter().position(|e| (e.rudder_deg - deg).abs() < 0.05) {
            Some(i) => {
                let old = entries[i].clone();
                entries[i] = new(Some(&old));
                let was = |x: Option<f64>| x.map_or("—".to_owned(), fmt);
                changes.push(format!(
                    "{condition} {deg}°: aω {} → {} °/s, T1 {} → {} s, T2 {} → {} s at {v_ref_kn} kn{speed_note}",
                    was(old.a_omega_deg_s),
                    fmt(entries[i].a_omega_deg_s.unwrap_or(0.0)),
                    was(old.t1_s),
                    fmt(entries[i].t1_s.unwrap_or(0.0)),
                    was(old.t2_s),
                    fmt(entries[i].t2_s.unwrap_or(0.0)),
                ));
            }
            None => {
                let at = entries.iter().position(|e| e.rudder_deg > deg).unwrap_or(entries.len());
                entries.insert(at, new(None));
                changes.push(format!(
                    "{condition} {deg}°: new row aω {} °/s, T1 {} s, T2 {} s at {v_ref_kn} kn{speed_note}",
                    fmt(entries[at].a_omega_deg_s.unwrap_or(0.0)),
                    fmt(entries[at].t1_s.unwrap_or(0.0)),
                    fmt(entries[at].t2_s.unwrap_or(0.0)),
                ));
            }
        }
        if let Some((a, t, d)) = r.circle_m {
            changes.push(format!(
                "{condition} {deg}°: turning circle from the record: advance {:.0} m, transfer {:.0} m, tactical \
                 diameter {:.0} m",
                a, t, d
            ));
        }
        changed.push(deg);
    }
    let mut target = raw.clone();
    let set = |t: &mut ShipFile, e: Vec<TurningEntry>| {
        if condition == "loaded" {
            t.loaded.turning.rudder = e;
        } else {
            t.ballast.turning.rudder = e;
        }
    };
    set(&mut target, entries.clone());
    // An old trial circle kept on a re-identified row must still agree with
    // the new model (the ship file's 25 % cross-check); if it does not, it
    // described the ship as she was, and goes.
    if Ship::new(target.clone(), file).is_err() {
        for e in entries.iter_mut().filter(|e| changed.iter().any(|d| (e.rudder_deg - d).abs() < 0.05)) {
            if e.advance_m.is_some() {
                e.advance_m = None;
                e.transfer_m = None;
                e.tactical_diameter_m = None;
                changes.push(format!(
                    "{condition} {}°: turning-circle figures left out (they disagree with the identified model by \
                     more than the file's 25 %: the model has no drift angle)",
                    fmt(e.rudder_deg)
                ));
            }
        }
        set(&mut target, entries.clone());
    }
    Ship::new(target.clone(), file)
        .map_err(|e| bad(format!("the updated table would not be a valid ship file: {e}")))?;

    // The text: the list of `condition.turning.rudder`, item by item.
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let bare: Vec<&str> = lines.iter().map(|l| l.trim_end_matches(['\n', '\r'])).collect();
    let place = find_list(&bare, condition).ok_or_else(|| {
        bad("cannot find the block list `rudder:` of `turning:` in the file's text (flow style?): edit by hand".into())
    })?;
    let old_rows = &cond.turning.rudder;
    if place.items.len() != old_rows.len() {
        return Err(bad(format!(
            "the text lists {} rudder rows where the file has {}: cannot edit in place",
            place.items.len(),
            old_rows.len()
        )));
    }
    let pad = " ".repeat(place.indent);
    // The source is the caller's text (a path): one line, whatever it holds.
    let source: String = source.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    let mut list = String::new();
    let mut dropped_comments = 0;
    for e in &entries {
        let is_changed = changed.iter().any(|d| (e.rudder_deg - d).abs() < 0.05);
        let old = old_rows.iter().position(|o| (o.rudder_deg - e.rudder_deg).abs() < 0.05);
        match (is_changed, old) {
            (false, Some(i)) if old_rows[i] == *e => {
                let (c, _, end) = place.items[i];
                for l in &lines[c..end] {
                    list.push_str(l);
                }
            }
            _ => {
                if let Some(i) = old {
                    let (c, s, _) = place.items[i];
                    dropped_comments += bare[c..s].iter().filter(|l| !l.trim().is_empty()).count();
                }
                let how = rows
                    .iter()
                    .find(|r| (round4(r.rudder_rad.to_degrees()) - e.rudder_deg).abs() < 0.05)
                    .map_or("", |r| r.how);
                list.push_str(&format!("{pad}# planner identify, {source}: {how}\n"));
                list.push_str(&format!("{pad}{}\n", row_text(e)));
            }
        }
    }
    if dropped_comments > 0 {
        changes
            .push(format!("{dropped_comments} comment line(s) above re-identified rows replaced by the source line"));
    }
    let first = place.items[0].0;
    let last = place.items[place.items.len() - 1].2;
    let mut out = String::new();
    for l in &lines[..first] {
        out.push_str(l);
    }
    out.push_str(&list);
    for l in &lines[last..] {
        out.push_str(l);
    }
    let back = Ship::from_yaml(&out, file).map_err(|e| bad(format!("the edited text does not read back: {e}")))?;
    if back.raw != target {
        return Err(bad("the edited text does not read back as the intended table: edit by hand".into()));
    }
    Ok(TableUpdate { condition, text: out, changes })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits() {
        assert_eq!(round4(1.55891), 1.559);
        assert_eq!(round4(12.7249), 12.72);
        assert_eq!(round4(0.0012345), 0.001235);
        assert_eq!(round4(245.61), 245.6);
    }
}
