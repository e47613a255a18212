//! The grammar of LLM text (docs/porting.md, "The grammar of LLM text"), written as a hand-made scanner over
//! ASCII: white space is space and tab, digits 0-9, letters A-Z and a-z; every rule must match a whole line.

fn is_ws(c: u8) -> bool {
    c == b' ' || c == b'\t'
}

/// A position in one line, as bytes (every character the rules name is ASCII).
#[derive(Clone, Copy)]
struct At<'a> {
    s: &'a [u8],
    i: usize,
}

impl<'a> At<'a> {
    fn ws(mut self) -> Self {
        while self.i < self.s.len() && is_ws(self.s[self.i]) {
            self.i += 1;
        }
        self
    }
    fn byte(self, b: u8) -> Option<Self> {
        (self.s.get(self.i) == Some(&b)).then(|| At { s: self.s, i: self.i + 1 })
    }
    fn word(self, w: &str) -> Option<Self> {
        // ASCII case-insensitive keyword
        let end = self.i + w.len();
        (end <= self.s.len() && self.s[self.i..end].eq_ignore_ascii_case(w.as_bytes())).then(|| At { s: self.s, i: end })
    }
    fn end(self) -> bool {
        self.i == self.s.len()
    }
    fn take_while(self, f: impl Fn(u8) -> bool) -> (Self, &'a [u8]) {
        let mut j = self.i;
        while j < self.s.len() && f(self.s[j]) {
            j += 1;
        }
        (At { s: self.s, i: j }, &self.s[self.i..j])
    }
    fn text(self, from: usize) -> &'a str {
        std::str::from_utf8(&self.s[from..self.i]).unwrap()
    }
}

/// Where a line may start after `WS MARKER`: with no marker, and after each marker it holds.
fn after_marker(line: &str) -> Vec<At<'_>> {
    let start = At { s: line.as_bytes(), i: 0 }.ws();
    let mut out = vec![start];
    if let Some(next) = start.byte(b'-').or_else(|| start.byte(b'*')) {
        out.push(next.ws());
    }
    let (digits_end, digits) = start.take_while(|b| b.is_ascii_digit());
    if !digits.is_empty() {
        if let Some(next) = digits_end.byte(b'.').or_else(|| digits_end.byte(b')')) {
            out.push(next.ws());
        }
    }
    out
}

/// `SUBTASK`, normalised: `Name(` + the arguments split at `,`, stripped, empty ones dropped, joined by `, `.
pub fn subtask(line: &str) -> Option<String> {
    for at in after_marker(line) {
        let mut starts = vec![at];
        let label = at.s.get(at.i).map_or(false, |&b| b == b'S' || b == b's')
            && at.s[at.i + 1..].starts_with(b"ubtask:"); // LABEL = [Ss]ubtask: as written, then WS
        if label {
            starts.push(At { s: at.s, i: at.i + 8 }.ws());
        }
        for at in starts {
            if let Some(found) = subtask_from(at) {
                return Some(found);
            }
        }
    }
    None
}

fn subtask_from(at: At) -> Option<String> {
    if !at.s.get(at.i).map_or(false, |b| b.is_ascii_uppercase()) {
        return None;
    }
    let (after_name, name) = at.take_while(|b| b.is_ascii_alphabetic());
    let open = after_name.ws().byte(b'(')?;
    let (close, arguments) = open.take_while(|b| b != b'(' && b != b')');
    let mut rest = close.byte(b')')?.ws();
    if let Some(dot) = rest.byte(b'.') {
        rest = dot;
    }
    if !rest.ws().end() {
        return None;
    }
    let arguments = std::str::from_utf8(arguments).unwrap();
    let parts: Vec<&str> = arguments.split(',').map(|a| a.trim_matches(|c| c == ' ' || c == '\t'))
        .filter(|a| !a.is_empty()).collect();
    Some(format!("{}({})", std::str::from_utf8(name).unwrap(), parts.join(", ")))
}

/// `< CLASS >` at `at` (after any white space): the class with each white-space run written as one space.
fn class(at: At) -> Option<(At, String)> {
    let open = at.byte(b'<')?;
    let (close, inner) = open.take_while(|b| b != b'>');
    let after = close.byte(b'>')?;
    let inner = std::str::from_utf8(inner).ok()?;
    let words: Vec<&str> = inner.split(|c| c == ' ' || c == '\t').collect();
    // CLASS = word (WS+ word)*: no white space at either end, every word of [A-Za-z0-9_]+
    let wordy = |w: &str| !w.is_empty() && w.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    if !wordy(words[0]) || !wordy(words[words.len() - 1]) {
        return None;
    }
    let kept: Vec<&str> = words.into_iter().filter(|w| !w.is_empty()).collect();
    if !kept.iter().all(|w| wordy(w)) {
        return None;
    }
    Some((after, kept.join(" ")))
}

/// `ID` = [0-9]+ (. [0-9]+)?
fn id<'a>(at: At<'a>) -> Option<(At<'a>, &'a str)> {
    let start = at.i;
    let (after, digits) = at.take_while(|b| b.is_ascii_digit());
    if digits.is_empty() {
        return None;
    }
    let mut end = after;
    if let Some(dot) = after.byte(b'.') {
        let (more, fraction) = dot.take_while(|b| b.is_ascii_digit());
        if !fraction.is_empty() {
            end = more;
        }
    }
    Some((end, end.text(start)))
}

/// `ARGUMENT` = WS < CLASS > WS ( ID )
fn argument(at: At) -> Option<(At, String)> {
    let (after_class, name) = class(at.ws())?;
    let open = after_class.ws().byte(b'(')?;
    let (after_id, number) = id(open)?;
    let close = after_id.byte(b')')?;
    Some((close, format!("<{}> ({})", name, number)))
}

/// `ACTION`, normalised: `[Verb]`, then for each argument one space and `<class> (id)`.
pub fn script_line(line: &str) -> Option<String> {
    for at in after_marker(line) {
        if let Some(found) = action_from(at) {
            return Some(found);
        }
    }
    None
}

fn action_from(at: At) -> Option<String> {
    let open = at.byte(b'[')?;
    let (close, verb) = open.take_while(|b| b.is_ascii_alphabetic());
    if verb.is_empty() {
        return None;
    }
    let mut at = close.byte(b']')?;
    let mut parts = vec![format!("[{}]", std::str::from_utf8(verb).unwrap())];
    while parts.len() < 3 {
        match argument(at) {
            Some((next, text)) => {
                parts.push(text);
                at = next;
            }
            None => break,
        }
    }
    at.ws().end().then(|| parts.join(" "))
}

/// `WS word WS \.? WS` with the word in any ASCII case: DONE and CONTINUE.
pub fn keyword_line(line: &str, word: &str) -> bool {
    let at = At { s: line.as_bytes(), i: 0 }.ws();
    match at.word(word) {
        Some(after) => {
            let after = after.ws();
            after.byte(b'.').unwrap_or(after).ws().end()
        }
        None => false,
    }
}

/// `PLAN` = WS plan: WS, any ASCII case.
pub fn plan_line(line: &str) -> bool {
    let at = At { s: line.as_bytes(), i: 0 }.ws();
    at.word("plan:").map_or(false, |a| a.ws().end())
}

/// `ASSERT`: the target `<class> (id)` and group 3 (the recovery text, white space stripped at both ends).
pub fn assertion(line: &str) -> Option<(String, String)> {
    let at = At { s: line.as_bytes(), i: 0 }.ws();
    let mut at = at.word("assert")?;
    for word in ["close", "to"] {
        let (next, space) = at.take_while(is_ws);
        if space.is_empty() {
            return None;
        }
        at = next.word(word)?;
    }
    let (next, space) = at.take_while(is_ws);
    if space.is_empty() {
        return None;
    }
    let (after_class, name) = class(next)?;
    let open = after_class.ws().byte(b'(')?;
    let (after_digits, digits) = open.take_while(|b| b.is_ascii_digit());
    if digits.is_empty() {
        return None;
    }
    let close = after_digits.byte(b')')?;
    let (next, space) = close.take_while(is_ws);
    if space.is_empty() {
        return None;
    }
    let rest = next.word("else:")?.ws();
    let recovery = std::str::from_utf8(&rest.s[rest.i..]).unwrap().trim_end_matches(|c| c == ' ' || c == '\t');
    Some((format!("<{}> ({})", name, std::str::from_utf8(digits).unwrap()), recovery.to_string()))
}

/// Lines split at LF only, one CR at the end of each dropped.
pub fn lines_of(text: &str) -> Vec<&str> {
    text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l)).collect()
}

pub fn is_blank(line: &str) -> bool {
    line.bytes().all(is_ws)
}

pub fn strip(line: &str) -> &str {
    line.trim_matches(|c| c == ' ' || c == '\t')
}
