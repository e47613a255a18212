//! costs.score (TTA* Eq. 1-9 with the selection rules of docs/spec-notes.md C1-C7) and the hashgram-v1
//! embedding of docs/embedding.md, written from fixtures/golden/README.md ("Cost terms") and porting.md.
//! Sums run in index order; the suites' tolerance of 1e-9 holds them (porting.md, "Numbers and JSON").

use crate::json::{number, quote, Value};
use crate::sha256::first_word;

const DIM: usize = 256;
const FIELDS: [&str; 9] = ["action", "config", "embedding", "expert", "future_lengths", "history", "observation",
                           "start_observation", "subtask"];

fn words(text: &str) -> Vec<String> {
    let lower: String = text.chars().map(|c| c.to_ascii_lowercase()).collect();
    lower.split(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit())).filter(|w| !w.is_empty())
        .map(str::to_string).collect()
}

pub fn embed(text: &str) -> Vec<f64> {
    let ws = words(text);
    let mut features: Vec<(String, f64)> = ws.iter().map(|w| (format!("w:{}", w), 1.0)).collect();
    for pair in ws.windows(2) {
        features.push((format!("b:{} {}", pair[0], pair[1]), 1.0));
    }
    for w in &ws {
        let padded: Vec<char> = format!("#{}#", w).chars().collect();
        for gram in padded.windows(3) {
            features.push((format!("c:{}", gram.iter().collect::<String>()), 0.5));
        }
    }
    let mut v = vec![0.0; DIM];
    for (feature, weight) in features {
        v[(first_word(feature.as_bytes()) % DIM as u32) as usize] += weight; // multiples of 0.5: exact
    }
    let length = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if length > 0.0 {
        v.iter_mut().for_each(|x| *x /= length);
    }
    v
}

fn sim(u: &[f64], v: &[f64]) -> f64 {
    let (uu, vv): (f64, f64) = (u.iter().map(|x| x * x).sum(), v.iter().map(|x| x * x).sum());
    if uu == 0.0 || vv == 0.0 {
        return 0.0;
    }
    (u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>() / (uu * vv).sqrt()).clamp(0.0, 1.0)
}

fn is_ascii_ws(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\r' | b'\x0b' | b'\x0c')
}

/// The end of an instance id `WS* ( digits (. digits)? )` starting at `i`, if one starts there.
fn instance_id_end(s: &[u8], mut i: usize) -> Option<usize> {
    while i < s.len() && is_ascii_ws(s[i]) {
        i += 1;
    }
    if s.get(i) != Some(&b'(') {
        return None;
    }
    let digits = |mut j: usize| {
        let start = j;
        while j < s.len() && s[j].is_ascii_digit() {
            j += 1;
        }
        (j > start).then_some(j)
    };
    let mut j = digits(i + 1)?;
    if s.get(j) == Some(&b'.') {
        if let Some(k) = digits(j + 1) {
            j = k;
        }
    }
    (s.get(j) == Some(&b')')).then_some(j + 1)
}

/// An action key: every instance id removed, ASCII white space collapsed (README "Cost terms"; V2).
fn action_key(action: &str) -> String {
    let s = action.as_bytes();
    let (mut kept, mut i) = (Vec::new(), 0);
    while i < s.len() {
        match instance_id_end(s, i) {
            Some(end) => i = end,
            None => {
                kept.push(s[i]);
                i += 1;
            }
        }
    }
    let kept = String::from_utf8(kept).unwrap(); // only ASCII bytes were removed
    kept.split(|c: char| c.is_ascii() && is_ascii_ws(c as u8)).filter(|w| !w.is_empty()).collect::<Vec<_>>().join(" ")
}

fn history_text(actions: &[&str]) -> String {
    actions.iter().map(|a| action_key(a)).collect::<Vec<_>>().join("; ")
}

fn norm(x: f64) -> f64 {
    1.0 - (-(x / 8.0).powi(3)).exp() // Eq. 8
}

fn softmax(sims: &[f64], temperature: f64) -> Vec<f64> {
    let top = sims.iter().cloned().fold(f64::NEG_INFINITY, f64::max); // Eq. 4, the maximum subtracted
    let e: Vec<f64> = sims.iter().map(|s| ((s - top) / temperature).exp()).collect();
    let total: f64 = e.iter().sum();
    e.iter().map(|x| x / total).collect()
}

// ---- the domain, field by field (README "Cost terms")

fn text<'a>(data: &'a Value, key: &str) -> Result<&'a str, String> {
    data.get(key).and_then(Value::as_str).ok_or(format!("field {}: expected a string", key))
}

fn texts<'a>(data: &'a Value, key: &str) -> Result<Vec<&'a str>, String> {
    match data.get(key) {
        Some(Value::Array(items)) => items.iter().map(|v| v.as_str().ok_or(format!("field {}: strings", key))).collect(),
        _ => Err(format!("field {}: expected a list of strings", key)),
    }
}

fn number_in(data: &Value, key: &str, low: f64, high: f64, low_open: bool) -> Result<f64, String> {
    match data.get(key) {
        Some(Value::Number { value, .. }) if (if low_open { *value > low } else { *value >= low }) && *value <= high => {
            Ok(*value)
        }
        _ => Err(format!("field {}: a number in {}{}, {}]", key, if low_open { "(" } else { "[" }, low, high)),
    }
}

fn count(value: &Value) -> Option<f64> {
    match value {
        Value::Number { value, integral: true } => Some(*value), // a count is an integer as written
        _ => None,
    }
}

struct Segment<'a> {
    subtask: &'a str,
    actions: Vec<&'a str>,
    observations: Vec<&'a str>,
}

pub fn score(data: &Value) -> Result<String, String> {
    for key in data.keys() {
        if !FIELDS.contains(&key) {
            return Err(format!("unexpected field {}", key));
        }
    }
    let config = match data.get("config") {
        Some(c @ Value::Object(_)) => c,
        _ => return Err("field config: expected an object".into()),
    };
    let top_k = config.get("top_k").and_then(count).filter(|k| *k >= 1.0).ok_or("config.top_k: an integer >= 1")?;
    let temperature = number_in(config, "temperature", 0.0, f64::INFINITY, true)?;
    let alpha = number_in(config, "alpha", 0.0, 1.0, false)?;
    if text(data, "embedding")? != "hashgram-v1" {
        return Err("embedding: only hashgram-v1".into());
    }
    let Some(Value::Array(raw)) = data.get("expert") else { return Err("field expert: expected a list".into()) };
    let mut expert = Vec::new();
    for s in raw {
        text(s, "goal")?;
        let segment = Segment { subtask: text(s, "subtask")?, actions: texts(s, "actions")?,
                                observations: texts(s, "observations")? };
        if segment.observations.len() != segment.actions.len() + 1 {
            return Err("an expert segment needs one observation more than actions".into());
        }
        expert.push(segment);
    }
    let (subtask, action, history) = (text(data, "subtask")?, text(data, "action")?, texts(data, "history")?);
    let (start, observation) = (text(data, "start_observation")?, text(data, "observation")?);
    let Some(Value::Array(raw_lengths)) = data.get("future_lengths") else { return Err("future_lengths: a list".into()) };
    let lengths: Vec<f64> = raw_lengths.iter().map(|v| count(v).filter(|n| (0.0..=1e6).contains(n)))
        .collect::<Option<_>>().ok_or("future_lengths: whole numbers in [0, 1000000]")?;

    // D_rel (C2): the top K by the mean of goal and start-state similarity, ties by position
    let (goal, start) = (embed(subtask), embed(start));
    let mut ranked: Vec<(f64, usize, f64)> = expert.iter().enumerate().map(|(i, s)| {
        let g = sim(&goal, &embed(s.subtask));
        (-(g + sim(&start, &embed(s.observations[0]))) / 2.0, i, g)
    }).collect();
    ranked.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap().then(a.1.cmp(&b.1)));
    ranked.truncate(top_k.min(ranked.len() as f64) as usize);
    let weights = softmax(&ranked.iter().map(|r| r.2).collect::<Vec<_>>(), temperature);
    // C_path (Eq. 3)
    let mut path_actions = history.clone();
    path_actions.push(action);
    let h = embed(&history_text(&path_actions));
    let c_path = 1.0 - ranked.iter().zip(&weights)
        .map(|(r, w)| w * sim(&h, &embed(&history_text(&expert[r.1].actions)))).sum::<f64>();
    // the state set S (C5) and C_state (Eq. 5)
    let key = action_key(action);
    let mut state_set = Vec::new();
    for r in &ranked {
        let s = &expert[r.1];
        for (t, a) in s.actions.iter().enumerate() {
            if t == history.len() || action_key(a) == key {
                state_set.push(s.observations[t]);
            }
        }
    }
    let obs = embed(observation);
    let best = state_set.iter().map(|o| sim(&obs, &embed(o))).fold(f64::NEG_INFINITY, f64::max);
    let c_state = if state_set.is_empty() { 1.0 } else { 1.0 - best }; // an empty S costs 1
    // D_prog's classes (C6) and C_key (Eq. 9)
    let (mut similar, mut miscellaneous) = (Vec::new(), Vec::new());
    for s in &expert {
        let keys: Vec<String> = s.actions.iter().map(|a| action_key(a)).collect();
        if !keys.contains(&key) {
            continue;
        }
        let g = sim(&goal, &embed(s.subtask));
        if g >= 0.6 {
            similar.push(keys);
        } else if g >= 0.3 {
            miscellaneous.push(keys);
        }
    }
    let (class, d_prog) = if !similar.is_empty() { ("similar", similar) }
        else if !miscellaneous.is_empty() { ("miscellaneous", miscellaneous) } else { ("none", Vec::new()) };
    let c_key = if d_prog.is_empty() { 1.0 } else {
        1.0 - d_prog.iter().map(|tau| (tau.iter().rposition(|k| *k == key).unwrap() + 1) as f64 / tau.len() as f64)
            .sum::<f64>() / d_prog.len() as f64
    };
    // C_action (Eq. 7) and f = g + h (Eq. 1, 2, 6)
    let c_action = if lengths.is_empty() { 1.0 } else { norm(lengths.iter().sum::<f64>() / lengths.len() as f64) };
    let g = alpha * c_path + (1.0 - alpha) * c_state;
    let hv = alpha * c_action + (1.0 - alpha) * c_key;
    let list = |xs: &[f64]| format!("[{}]", xs.iter().map(|x| number(*x)).collect::<Vec<_>>().join(","));
    Ok(format!("{{\"relevant\":[{}],\"weights\":{},\"state_set_size\":{},\"d_prog_class\":{},\"c_path\":{},\
                \"c_state\":{},\"c_action\":{},\"c_key\":{},\"g\":{},\"h\":{},\"f\":{}}}",
               ranked.iter().map(|r| r.1.to_string()).collect::<Vec<_>>().join(","), list(&weights), state_set.len(),
               quote(class), number(c_path), number(c_state), number(c_action), number(c_key), number(g), number(hv),
               number(g + hv)))
}
