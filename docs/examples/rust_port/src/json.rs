//! A small strict JSON reader and writer (RFC 8259), standard library only.
//!
//! A number keeps whether it was written as an integer, so that a count `8` is told from `8.0` (porting.md,
//! "Numbers and JSON"). A lone
//! surrogate escape (`"\ud800"`) is read as U+FFFD with `lone_surrogate` set: outside every suite's domain
//! (spec-notes V1) at the top level, and what the reference cannot write when it reaches an answer.

pub enum Value {
    Null,
    Bool(bool),
    Number { value: f64, integral: bool }, // integral: written without fraction or exponent
    Str { text: String, lone_surrogate: bool },
    Array(Vec<Value>),
    Object(Vec<(String, Value)>), // in order; a repeated key: the last one counts (`get` searches from the end)
}

impl Value {
    pub fn get(&self, key: &str) -> Option<&Value> {
        match self {
            Value::Object(fields) => fields.iter().rev().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
    pub fn keys(&self) -> Vec<&str> {
        match self {
            Value::Object(fields) => fields.iter().map(|(k, _)| k.as_str()).collect(),
            _ => Vec::new(),
        }
    }
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::Str { text, .. } => Some(text),
            _ => None,
        }
    }
}

/// The deepest nesting read; deeper input is refused (no suite of this port has a nested field).
const MAX_DEPTH: usize = 512;

pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    pub lone_surrogate: bool, // anywhere in the text, a key included
    pub too_large: bool,      // a number beyond the largest double
}

pub fn parse(text: &str) -> Result<(Value, Reader<'_>), String> {
    let mut reader = Reader { bytes: text.as_bytes(), at: 0, lone_surrogate: false, too_large: false };
    let value = reader.value(0)?;
    reader.skip();
    if reader.at != reader.bytes.len() {
        return Err(format!("extra data at byte {}", reader.at));
    }
    Ok((value, reader))
}

impl<'a> Reader<'a> {
    fn skip(&mut self) {
        while self.at < self.bytes.len() && matches!(self.bytes[self.at], b' ' | b'\t' | b'\n' | b'\r') {
            self.at += 1;
        }
    }
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.at).copied()
    }
    fn literal(&mut self, word: &str, value: Value) -> Result<Value, String> {
        if self.bytes[self.at..].starts_with(word.as_bytes()) {
            self.at += word.len();
            Ok(value)
        } else {
            Err(format!("expecting a value at byte {}", self.at))
        }
    }
    fn value(&mut self, depth: usize) -> Result<Value, String> {
        if depth > MAX_DEPTH {
            return Err("nested too deeply".into());
        }
        self.skip();
        match self.peek() {
            Some(b'{') => {
                let mut fields = Vec::new();
                if self.opened_empty(b'}') {
                    return Ok(Value::Object(fields));
                }
                loop {
                    self.skip();
                    if self.peek() != Some(b'"') {
                        return Err(format!("expecting a key at byte {}", self.at));
                    }
                    let key = self.string()?;
                    self.skip();
                    if self.peek() != Some(b':') {
                        return Err(format!("expecting ':' at byte {}", self.at));
                    }
                    self.at += 1;
                    let value = self.value(depth + 1)?;
                    fields.push((key, value));
                    if self.closed(b'}')? {
                        return Ok(Value::Object(fields));
                    }
                }
            }
            Some(b'[') => {
                let mut items = Vec::new();
                if self.opened_empty(b']') {
                    return Ok(Value::Array(items));
                }
                loop {
                    items.push(self.value(depth + 1)?);
                    if self.closed(b']')? {
                        return Ok(Value::Array(items));
                    }
                }
            }
            Some(b'"') => {
                let before = self.lone_surrogate;
                self.lone_surrogate = false;
                let text = self.string()?;
                let lone = self.lone_surrogate;
                self.lone_surrogate |= before;
                Ok(Value::Str { text, lone_surrogate: lone })
            }
            Some(b't') => self.literal("true", Value::Bool(true)),
            Some(b'f') => self.literal("false", Value::Bool(false)),
            Some(b'n') => self.literal("null", Value::Null),
            _ => self.number(),
        }
    }
    /// Past an opening bracket: whether the closing one follows at once (an empty list or object).
    fn opened_empty(&mut self, closing: u8) -> bool {
        self.at += 1;
        self.skip();
        let empty = self.peek() == Some(closing);
        if empty {
            self.at += 1;
        }
        empty
    }
    /// After an item: a comma (more items follow: false) or the closing bracket (true).
    fn closed(&mut self, closing: u8) -> Result<bool, String> {
        self.skip();
        match self.peek() {
            Some(b',') => {
                self.at += 1;
                Ok(false)
            }
            Some(b) if b == closing => {
                self.at += 1;
                Ok(true)
            }
            _ => Err(format!("expecting ',' or '{}' at byte {}", closing as char, self.at)),
        }
    }
    fn digits(&mut self) -> usize {
        let start = self.at;
        while matches!(self.peek(), Some(b'0'..=b'9')) {
            self.at += 1;
        }
        self.at - start
    }
    fn number(&mut self) -> Result<Value, String> {
        let start = self.at;
        if self.peek() == Some(b'-') {
            self.at += 1;
        }
        match self.peek() {
            Some(b'0') => self.at += 1,
            Some(b'1'..=b'9') => {
                self.digits();
            }
            _ => return Err(format!("expecting a value at byte {}", start)),
        }
        if self.peek() == Some(b'.') {
            self.at += 1;
            if self.digits() == 0 {
                return Err(format!("expecting digits at byte {}", self.at));
            }
        }
        if matches!(self.peek(), Some(b'e' | b'E')) {
            self.at += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.at += 1;
            }
            if self.digits() == 0 {
                return Err(format!("expecting digits at byte {}", self.at));
            }
        }
        let text = std::str::from_utf8(&self.bytes[start..self.at]).unwrap();
        let value: f64 = text.parse().map_err(|_| format!("bad number {}", text))?;
        if !value.is_finite() {
            self.too_large = true;
        }
        Ok(Value::Number { value, integral: !text.contains(['.', 'e', 'E']) })
    }
    fn hex4(&mut self) -> Result<u32, String> {
        let hex = self.bytes.get(self.at..self.at + 4).ok_or("a short \\u escape")?;
        let text = std::str::from_utf8(hex).map_err(|_| "a bad \\u escape")?;
        if !text.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err("a bad \\u escape".into());
        }
        self.at += 4;
        Ok(u32::from_str_radix(text, 16).unwrap())
    }
    fn string(&mut self) -> Result<String, String> {
        self.at += 1; // the opening quote
        let mut out = String::new();
        loop {
            let start = self.at;
            while let Some(b) = self.peek() {
                if b == b'"' || b == b'\\' || b < 0x20 {
                    break;
                }
                self.at += 1;
            }
            out.push_str(std::str::from_utf8(&self.bytes[start..self.at]).unwrap());
            match self.peek() {
                Some(b'"') => {
                    self.at += 1;
                    return Ok(out);
                }
                Some(b'\\') => {
                    self.at += 1;
                    let escape = self.peek().ok_or("an unfinished escape")?;
                    self.at += 1;
                    match escape {
                        b'"' => out.push('"'),
                        b'\\' => out.push('\\'),
                        b'/' => out.push('/'),
                        b'b' => out.push('\u{8}'),
                        b'f' => out.push('\u{c}'),
                        b'n' => out.push('\n'),
                        b'r' => out.push('\r'),
                        b't' => out.push('\t'),
                        b'u' => {
                            let unit = self.hex4()?;
                            let code = if (0xD800..0xDC00).contains(&unit)
                                && self.bytes[self.at..].starts_with(b"\\u")
                            {
                                let save = self.at;
                                self.at += 2;
                                let low = self.hex4()?;
                                if (0xDC00..0xE000).contains(&low) {
                                    Some(0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00))
                                } else {
                                    self.at = save;
                                    None
                                }
                            } else if (0xD800..0xE000).contains(&unit) {
                                None
                            } else {
                                Some(unit)
                            };
                            match code.and_then(char::from_u32) {
                                Some(c) => out.push(c),
                                None => {
                                    self.lone_surrogate = true;
                                    out.push('\u{FFFD}');
                                }
                            }
                        }
                        _ => return Err("a bad escape".into()),
                    }
                }
                _ => return Err("an unterminated string or a control character in it".into()),
            }
        }
    }
}

/// A JSON string literal: `"` and `\` escaped, control characters as `\u00XX`, everything else as is.
pub fn quote(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A finite double as a JSON number: Rust's shortest text that reads back as the same double.
pub fn number(value: f64) -> String {
    format!("{}", value)
}
