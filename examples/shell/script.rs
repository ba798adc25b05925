//! The shell's input script (`--script`): pointer moves, presses and keys at given ticks.

/// One scripted input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Action {
    Move(f32, f32),
    Down,
    Up,
    Key(char),
}

/// The keys the shell answers to, as the script names them.
pub(crate) const KEYS: &str = "1234avfxhrdcpst?";

/// Parses a script: `(tick, action)` in tick order, or a message naming the bad line.
pub(crate) fn parse_script(text: &str) -> Result<Vec<(u64, Action)>, String> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |why: &str| format!("script line {}: {why}: '{line}'", k + 1);
        let words: Vec<&str> = line.split_whitespace().collect();
        let tick: u64 = words[0]
            .parse()
            .map_err(|_| bad("the first word must be a tick number"))?;
        let number = |w: Option<&&str>| -> Result<f32, String> {
            w.and_then(|w| w.parse::<f32>().ok())
                .filter(|v| v.is_finite() && (-1e5..1e5).contains(v))
                .ok_or_else(|| bad("move needs two finite coordinates"))
        };
        let action = match (words.get(1).copied(), words.len()) {
            (Some("move"), 4) => Action::Move(number(words.get(2))?, number(words.get(3))?),
            (Some("down"), 2) => Action::Down,
            (Some("up"), 2) => Action::Up,
            (Some("key"), 3) => {
                let mut chars = words[2].chars();
                match (chars.next().map(|c| c.to_ascii_lowercase()), chars.next()) {
                    (Some(c), None) if KEYS.contains(c) => Action::Key(c),
                    _ => return Err(bad(&format!("key must be one of {KEYS}"))),
                }
            }
            _ => return Err(bad("expected 'move X Y', 'down', 'up' or 'key K'")),
        };
        if out.last().is_some_and(|&(t, _)| t > tick) {
            return Err(bad("ticks must not go back"));
        }
        out.push((tick, action));
    }
    Ok(out)
}
