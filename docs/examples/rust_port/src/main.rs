//! A port of lhref's `parse.*` and `costs.score` golden suites in Rust with the standard library only, written
//! from fixtures/golden/README.md, docs/embedding.md and docs/porting.md ("The grammar of LLM text", "Numbers
//! and JSON").
//!
//! It speaks the protocol of `lhref golden run SUITE`: started as `PROGRAM SUITE`, it reads one input object
//! per line on stdin and writes one JSON answer per line, `{"error": ...}` for an input outside the domain.
//! Check it with `lhref golden conform --port PROGRAM --suites parse.plan,...,costs.score --hostile`.

mod costs;
mod grammar;
mod json;
mod sha256;

use grammar::{assertion, is_blank, keyword_line, lines_of, plan_line, script_line, strip, subtask};
use json::{number, quote, Value};
use std::io::{BufRead, Write};

/// An answer: a result, or an input outside the domain.
enum Answer {
    Result(String),
    OutOfDomain(String),
}

fn strings(items: &[String]) -> String {
    format!("[{}]", items.iter().map(|s| quote(s)).collect::<Vec<_>>().join(","))
}

/// parse.plan and each block of parse.alternatives: the subtasks and the rejected lines.
fn plan(lines: &[&str]) -> (Vec<String>, Vec<String>) {
    let (mut items, mut rejected) = (Vec::new(), Vec::new());
    for line in lines.iter().filter(|l| !is_blank(l)) {
        match subtask(line) {
            Some(s) => items.push(s),
            None => rejected.push(line.to_string()),
        }
    }
    (items, rejected)
}

fn run_plan(text: &str) -> String {
    let (items, rejected) = plan(&lines_of(text));
    format!("{{\"items\":{},\"rejected\":{}}}", strings(&items), strings(&rejected))
}

fn run_alternatives(text: &str) -> String {
    let (mut plans, mut rejected, mut block) = (Vec::new(), Vec::new(), Vec::new());
    let mut lines = lines_of(text);
    lines.push(""); // a blank line after the last one closes the last block
    for line in lines {
        if !is_blank(line) {
            block.push(line);
            continue;
        }
        if !block.is_empty() {
            let (items, bad) = plan(&block);
            rejected.extend(bad);
            if !items.is_empty() {
                plans.push(strings(&items));
            }
            block.clear();
        }
    }
    format!("{{\"plans\":[{}],\"rejected\":{}}}", plans.join(","), strings(&rejected))
}

fn run_action(text: &str) -> String {
    let mut rejected = Vec::new();
    for line in lines_of(text).into_iter().filter(|l| !is_blank(l)) {
        if let Some(action) = script_line(line) {
            return format!("{{\"action\":{},\"rejected\":{}}}", quote(&action), strings(&rejected));
        }
        rejected.push(line.to_string());
    }
    format!("{{\"action\":null,\"rejected\":{}}}", strings(&rejected))
}

fn run_future(text: &str) -> String {
    let (mut count, mut done, mut rejected) = (0, false, Vec::new());
    for line in lines_of(text).into_iter().filter(|l| !is_blank(l)) {
        if script_line(line).is_some() {
            count += 1;
        } else if keyword_line(line, "done") {
            done = true;
        } else {
            rejected.push(line.to_string());
        }
    }
    let length = if count == 0 && !done { "null".to_string() } else { count.to_string() };
    format!("{{\"length\":{},\"rejected\":{}}}", length, strings(&rejected))
}

fn step(kind: &str, text: &str, recovery: Option<&str>) -> String {
    format!("{{\"kind\":{},\"text\":{},\"recovery\":{}}}", quote(kind), quote(text),
            recovery.map_or("null".to_string(), quote))
}

fn run_script_plan(text: &str) -> String {
    let mut lines = lines_of(text);
    if let Some(last) = lines.iter().rposition(|l| plan_line(l)) {
        lines = lines.split_off(last + 1); // only the lines after the last `Plan:` line
    }
    let mut steps = Vec::new();
    for line in lines.into_iter().filter(|l| !is_blank(l)) {
        let stripped = strip(line);
        let recovered = assertion(line).and_then(|(target, rest)| script_line(&rest).map(|r| (target, r)));
        steps.push(if stripped.starts_with('#') {
            step("header", stripped, None)
        } else if keyword_line(line, "continue") {
            step("continue", "CONTINUE", None)
        } else if let Some((target, recovery)) = recovered {
            step("assert", &target, Some(&recovery))
        } else if let Some(action) = script_line(line) {
            step("action", &action, None)
        } else {
            step("bad", stripped, None)
        });
    }
    format!("{{\"steps\":[{}]}}", steps.join(","))
}

/// The three-decimal form of porting.md, "Numbers and JSON": Rust's `{:.3}` rounds the exact binary value,
/// ties to even, and keeps the sign of zero, as the reference does.
fn point(value: &Value) -> Option<[f64; 3]> {
    match value {
        Value::Array(items) if items.len() == 3 => {
            let mut out = [0.0; 3];
            for (slot, item) in out.iter_mut().zip(items) {
                match item {
                    Value::Number { value, .. } if value.is_finite() => *slot = *value,
                    _ => return None,
                }
            }
            Some(out)
        }
        _ => None,
    }
}

fn non_empty_text(value: Option<&Value>) -> Option<(&str, bool)> {
    match value {
        Some(Value::Str { text, lone_surrogate }) if !text.is_empty() => Some((text, *lone_surrogate)),
        _ => None,
    }
}

/// parse.report: the text from the first `{` to the last `}` as one strict JSON object; None when unreadable.
fn report(text: &str) -> Result<Option<String>, String> {
    let (first, last) = match (text.find('{'), text.rfind('}')) {
        (Some(f), Some(l)) if l > f => (f, l),
        _ => return Ok(None),
    };
    let data = match json::parse(&text[first..=last]) {
        Ok((data, _)) => data,
        Err(_) => return Ok(None),
    };
    let success = match data.get("success") {
        Some(Value::Bool(b)) => *b,
        _ => return Ok(None),
    };
    let empty = Value::Array(Vec::new());
    let items = match data.get("residuals").unwrap_or(&empty) {
        Value::Array(items) => items,
        _ => return Ok(None),
    };
    let mut residuals = Vec::new();
    let mut unwritable = false; // a lone surrogate escape that would reach the answer
    for item in items {
        if !matches!(item, Value::Object(_)) {
            return Ok(None);
        }
        let (Some((object, lone_o)), Some((action, lone_a))) =
            (non_empty_text(item.get("object")), non_empty_text(item.get("action"))) else { return Ok(None) };
        let target = match item.get("target") {
            Some(t @ Value::Array(_)) => match point(t) {
                Some([x, y, z]) => format!("({:.3}, {:.3}, {:.3})", x, y, z),
                None => return Ok(None),
            },
            other => match non_empty_text(other) {
                Some((t, lone)) => {
                    unwritable |= lone;
                    t.to_string()
                }
                None => return Ok(None),
            },
        };
        let Some([x, y, z]) = item.get("location").and_then(point) else { return Ok(None) };
        unwritable |= lone_o || lone_a;
        residuals.push(format!("{{\"object\":{},\"location\":[{},{},{}],\"action\":{},\"target\":{}}}",
                               quote(object), number(x), number(y), number(z), quote(action), quote(&target)));
    }
    if unwritable {
        return Err("the report holds a lone surrogate, which an answer cannot carry".into());
    }
    Ok(Some(format!("{{\"success\":{},\"residuals\":[{}]}}", success, residuals.join(","))))
}

fn run_report(text: &str) -> Answer {
    match report(text) {
        Ok(Some(r)) => Answer::Result(format!("{{\"report\":{}}}", r)),
        Ok(None) => Answer::Result("{\"report\":null}".into()),
        Err(e) => Answer::OutOfDomain(e),
    }
}

fn answer(suite: &str, line: &[u8]) -> Answer {
    let Ok(text) = std::str::from_utf8(line) else { return Answer::OutOfDomain("not UTF-8".into()) };
    let (data, reader) = match json::parse(text) {
        Ok(parsed) => parsed,
        Err(e) => return Answer::OutOfDomain(format!("not valid JSON: {}", e)),
    };
    if reader.lone_surrogate {
        return Answer::OutOfDomain("a string holds a lone surrogate".into());
    }
    if reader.too_large {
        return Answer::OutOfDomain("a number too large for a double".into());
    }
    if !matches!(data, Value::Object(_)) {
        return Answer::OutOfDomain("expected an object".into());
    }
    if suite == "costs.score" {
        return match costs::score(&data) {
            Ok(json) => Answer::Result(json),
            Err(message) => Answer::OutOfDomain(message),
        };
    }
    if !data.keys().iter().all(|k| *k == "text") {
        return Answer::OutOfDomain("expected an object with the one field 'text'".into());
    }
    let Some(text) = data.get("text").and_then(Value::as_str) else {
        return Answer::OutOfDomain("field 'text': expected a string".into());
    };
    match suite {
        "parse.plan" => Answer::Result(run_plan(text)),
        "parse.alternatives" => Answer::Result(run_alternatives(text)),
        "parse.action" => Answer::Result(run_action(text)),
        "parse.future" => Answer::Result(run_future(text)),
        "parse.script_plan" => Answer::Result(run_script_plan(text)),
        _ => run_report(text),
    }
}

const SUITES: [&str; 7] = ["parse.plan", "parse.alternatives", "parse.action", "parse.future", "parse.script_plan",
                           "parse.report", "costs.score"];

fn main() {
    let suite = std::env::args().last().unwrap_or_default();
    if !SUITES.contains(&suite.as_str()) {
        eprintln!("unknown suite {:?}; this port answers {}", suite, SUITES.join(", "));
        std::process::exit(2);
    }
    let stdin = std::io::stdin();
    let mut out = std::io::stdout().lock();
    for line in stdin.lock().split(b'\n') {
        let line = line.expect("stdin");
        if line.iter().all(|b| b" \t\r\x0b\x0c".contains(b)) {
            continue; // a line of ASCII white space only gets no answer, as in `golden run`
        }
        let text = match answer(&suite, &line) {
            Answer::Result(json) => json,
            Answer::OutOfDomain(message) => format!("{{\"error\":{}}}", quote(&message)),
        };
        writeln!(out, "{}", text).and_then(|_| out.flush()).expect("stdout");
    }
}
