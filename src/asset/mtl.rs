//! MTL texture statements: `map_Kd -s 2 2 1 wood.png`. tobj hands over everything after the
//! keyword; this splits the options (the MTL spec's, with their argument counts) from the
//! file name, which may contain spaces, and keeps the one lucerna uses: `-bm`, the bump
//! (normal map) multiplier.

/// A texture statement's file and options.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MapStatement {
    /// The file name as written (relative to the MTL file).
    pub file: String,
    /// `-bm` (1 when absent).
    pub bump_multiplier: f32,
}

/// How many arguments each option takes; `-o`, `-s` and `-t` take one to three numbers.
fn arguments(option: &str) -> Option<(usize, usize)> {
    match option {
        "-blendu" | "-blendv" | "-cc" | "-clamp" | "-bm" | "-boost" | "-texres" | "-imfchan" | "-type" => Some((1, 1)),
        "-mm" => Some((2, 2)),
        "-o" | "-s" | "-t" => Some((1, 3)),
        _ => None,
    }
}

/// Parses what follows a `map_*` / `bump` / `norm` keyword. The error says what is wrong.
pub(crate) fn parse_map_statement(text: &str) -> Result<MapStatement, String> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let mut bump_multiplier = 1.0;
    let mut i = 0;
    while let Some(&word) = words.get(i) {
        let Some((min, max)) = arguments(word) else { break };
        let is_number = |w: &&str| w.parse::<f32>().is_ok();
        let given = words[i + 1..].iter().take(max).take_while(|w| if min == max { true } else { is_number(w) }).count();
        if given < min {
            return Err(format!("option {word} needs {min} argument{} before the file name", if min > 1 { "s" } else { "" }));
        }
        if word == "-bm" {
            let value = words[i + 1];
            bump_multiplier = match value.parse::<f32>() {
                Ok(v) if v.is_finite() => v,
                _ => return Err(format!("-bm takes a number, not '{value}'")),
            };
        }
        i += 1 + given;
    }
    let file = words[i.min(words.len())..].join(" ");
    if file.is_empty() {
        return Err("no file name".into());
    }
    Ok(MapStatement { file, bump_multiplier })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plain_file_name_has_no_options() {
        assert_eq!(parse_map_statement("cube-normal.png"), Ok(MapStatement { file: "cube-normal.png".into(), bump_multiplier: 1.0 }));
        assert_eq!(parse_map_statement("my texture.png").map(|m| m.file), Ok("my texture.png".into()), "spaces kept");
    }

    #[test]
    fn options_are_skipped_and_bm_is_kept() {
        let m = parse_map_statement("-bm 0.5 -s 2 2 -clamp on normal.png");
        assert_eq!(m, Ok(MapStatement { file: "normal.png".into(), bump_multiplier: 0.5 }));
        let m = parse_map_statement("-o 0.1 -mm 0 1 -imfchan r bump.png");
        assert_eq!(m.map(|m| m.file), Ok("bump.png".into()));
    }

    #[test]
    fn bad_options_say_what_is_wrong() {
        assert_eq!(parse_map_statement("-bm"), Err("option -bm needs 1 argument before the file name".into()));
        assert_eq!(parse_map_statement("-bm strong n.png"), Err("-bm takes a number, not 'strong'".into()));
        assert_eq!(parse_map_statement("-bm 2"), Err("no file name".into()));
        assert!(parse_map_statement("-s n.png").is_err_and(|e| e.contains("-s needs 1 argument")));
    }
}
