//! Logical lines and numbers of OBJ and MTL text.

/// Split text into logical lines: comments removed, backslash continuations
/// joined. Each logical line carries the number of its first physical line.
pub(super) fn logical_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut pending: Option<(usize, String)> = None;
    for (k, raw) in text.lines().enumerate() {
        let number = k + 1;
        let content = raw.split('#').next().unwrap_or("").trim_end();
        let (content, continued) = match content.strip_suffix('\\') {
            Some(head) => (head, true),
            None => (content, false),
        };
        let (start, mut buffer) = pending.take().unwrap_or((number, String::new()));
        buffer.push(' ');
        buffer.push_str(content);
        if continued {
            pending = Some((start, buffer));
        } else {
            out.push((start, buffer));
        }
    }
    if let Some(p) = pending {
        out.push(p);
    }
    out
}

/// A finite floating-point number, or a message naming the token.
pub(super) fn number(token: &str, what: &str) -> Result<f64, String> {
    match token.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("{what} '{token}' is not a finite number")),
        Err(_) => Err(format!("{what} '{token}' is not a number")),
    }
}
