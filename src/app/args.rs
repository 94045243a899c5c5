//! The command-line arguments every example accepts:
//! `--headless --frames N --out PATH.png --size WxH --input SCRIPT`.

use std::fmt::Display;
use std::ops::RangeInclusive;
use std::path::PathBuf;
use std::str::FromStr;

use super::settings::Settings;
use crate::error::{Error, Result};

/// What a program takes besides the common arguments, for [`crate::run_main_with`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Cli<'a> {
    /// Its own part of the usage line (`"PATH.obj [--texture PATH.png]"`).
    pub usage: &'a str,
    /// The names of its `--NAME VALUE` options.
    pub options: &'a [&'a str],
    /// How many arguments that are not options it takes at most (the viewer's model path).
    pub positional: usize,
}

/// The usage line printed with argument errors.
pub const USAGE: &str = "options: --headless  --frames N (default 1)  --out PATH.png (default <example>.png)  --size WxH (default 800x600)  --input SCRIPT  --overlay  --help";

/// Parsed example arguments.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Args {
    /// `--headless`.
    pub headless: bool,
    /// `--frames N`.
    pub frames: Option<u32>,
    /// `--out PATH`.
    pub out: Option<PathBuf>,
    /// `--size WxH`.
    pub size: Option<(u32, u32)>,
    /// `--help`.
    pub help: bool,
    /// `--overlay`: show the debug overlay headless too.
    pub overlay: bool,
    /// `--input FILE`: an input script ([`crate::input::InputScript`]) played into the run.
    pub input: Option<PathBuf>,
    /// Anything not recognised as one of the above is an error, except options listed in
    /// `extra` when parsing with [`Args::parse_with`]: those land here as (name, value).
    pub extra: Vec<(String, String)>,
    /// Arguments that are not options (e.g. the viewer's model path), in order.
    pub positional: Vec<String>,
}

impl Args {
    /// Parses `args` (without the program name).
    pub fn parse<I: IntoIterator<Item = String>>(args: I) -> Result<Self> {
        Args::parse_with(args, &[])
    }

    /// Parses `args`, also accepting `--NAME VALUE` for each name in `extra` (e.g. the bench's `--scene`).
    pub fn parse_with<I: IntoIterator<Item = String>>(args: I, extra: &[&str]) -> Result<Self> {
        let mut parsed = Args::default();
        let mut it = args.into_iter();
        while let Some(arg) = it.next() {
            let mut value = |name: &str| it.next().ok_or_else(|| Error::InvalidArgument(format!("{name} needs a value; {USAGE}")));
            match arg.as_str() {
                "--headless" => parsed.headless = true,
                "--help" | "-h" => parsed.help = true,
                "--overlay" => parsed.overlay = true,
                "--frames" => {
                    let v = value("--frames")?;
                    let n: u32 = v.parse().map_err(|_| Error::InvalidArgument(format!("--frames {v:?}: not a whole number; {USAGE}")))?;
                    if n == 0 {
                        return Err(Error::InvalidArgument(format!("--frames 0: at least one frame is needed; {USAGE}")));
                    }
                    parsed.frames = Some(n);
                }
                "--out" => parsed.out = Some(PathBuf::from(value("--out")?)),
                "--input" => parsed.input = Some(PathBuf::from(value("--input")?)),
                "--size" => {
                    let v = value("--size")?;
                    parsed.size = Some(parse_size(&v)?);
                }
                other if other.starts_with("--") && extra.contains(&&other[2..]) => {
                    let name = other[2..].to_string();
                    let v = value(other)?;
                    parsed.extra.push((name, v));
                }
                other if !other.starts_with('-') => parsed.positional.push(other.to_string()),
                other => return Err(Error::InvalidArgument(format!("unknown argument {other:?}; {USAGE}"))),
            }
        }
        Ok(parsed)
    }

    /// The value of an extra option.
    pub fn extra(&self, name: &str) -> Option<&str> {
        self.extra.iter().rev().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }

    /// The value of `--NAME` as a number within `range`, or `default` when it is absent; a
    /// value that is not one is an error naming the option and the range.
    pub fn number<T: FromStr + PartialOrd + Display>(&self, name: &str, default: T, range: RangeInclusive<T>) -> Result<T> {
        let Some(v) = self.extra(name) else { return Ok(default) };
        match v.parse::<T>() {
            Ok(n) if range.contains(&n) => Ok(n),
            _ => Err(Error::InvalidArgument(format!("--{name} {v:?}: expected a number in {}..={}", range.start(), range.end()))),
        }
    }

    /// The value of `--NAME`, one of `choices` (the first when absent).
    pub fn choice<'c>(&self, name: &str, choices: &[&'c str]) -> Result<&'c str> {
        let first = choices.first().copied().unwrap_or_default();
        let Some(v) = self.extra(name) else { return Ok(first) };
        choices
            .iter()
            .copied()
            .find(|c| *c == v)
            .ok_or_else(|| Error::InvalidArgument(format!("--{name} {v:?}: expected one of {}", choices.join(", "))))
    }

    /// Applies the arguments to `settings`, reading the `--input` script (a file that cannot be
    /// read or parsed fails naming it and the line). `program` names the default `--out`
    /// (`<program>.png`).
    pub fn apply(&self, settings: &mut Settings, program: &str) -> Result<()> {
        if let Some(path) = &self.input {
            settings.input = Some(crate::input::InputScript::load(path)?);
        }
        if self.headless {
            settings.headless = true;
        }
        if self.overlay {
            settings.overlay = Some(true);
        }
        if let Some(n) = self.frames {
            settings.frames = n;
            settings.window_frames = Some(n);
        }
        if let Some((w, h)) = self.size {
            settings.width = w;
            settings.height = h;
        }
        settings.out = Some(self.out.clone().unwrap_or_else(|| PathBuf::from(format!("{program}.png"))));
        Ok(())
    }
}

/// Parses `WxH` (e.g. `800x600`), each side 1..=16384.
pub fn parse_size(text: &str) -> Result<(u32, u32)> {
    let bad = || Error::InvalidArgument(format!("--size {text:?}: expected WxH such as 800x600, each side 1..=16384"));
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

/// The running program's name (file stem of `argv[0]`), for default output names.
pub fn program_name() -> String {
    std::env::args()
        .next()
        .and_then(|p| std::path::Path::new(&p).file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "lucerna".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Args> {
        Args::parse(args.iter().map(|s| s.to_string()))
    }

    #[test]
    fn parses_every_option() {
        let a = parse(&["--headless", "--frames", "10", "--out", "x.png", "--size", "64x48", "--input", "walk.txt"]).ok();
        assert_eq!(
            a,
            Some(Args {
                headless: true,
                frames: Some(10),
                out: Some("x.png".into()),
                size: Some((64, 48)),
                help: false,
                overlay: false,
                input: Some("walk.txt".into()),
                extra: vec![],
                positional: vec![]
            })
        );
    }

    #[test]
    fn defaults_out_to_the_program_name() {
        let mut s = Settings::default();
        parse(&["--headless"]).map(|a| a.apply(&mut s, "triangle")).ok();
        assert!(s.input.is_none());
        assert_eq!(s.out, Some(PathBuf::from("triangle.png")));
        assert_eq!((s.width, s.height, s.frames), (800, 600, 1));
    }

    #[test]
    fn rejects_bad_arguments_with_clear_messages() {
        let msg = |args: &[&str]| parse(args).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(msg(&["--size", "800"]).contains("expected WxH"));
        assert!(msg(&["--size", "0x10"]).contains("expected WxH"));
        assert!(msg(&["--frames", "many"]).contains("not a whole number"));
        assert!(msg(&["--frames", "0"]).contains("at least one frame"));
        assert!(msg(&["--frames"]).contains("needs a value"));
        assert!(msg(&["--bogus"]).contains("unknown argument \"--bogus\""));
    }

    #[test]
    fn numbers_and_choices_are_checked_against_what_the_program_takes() {
        let a = Args::parse_with(["--grid", "64", "--normals", "flat", "--n", "9000"].map(String::from), &["grid", "normals", "n"]);
        let a = a.unwrap_or_default();
        assert_eq!(a.number("grid", 150usize, 2..=4096).ok(), Some(64));
        assert_eq!(a.number("absent", 150usize, 2..=4096).ok(), Some(150));
        let e = a.number("n", 1usize, 2..=4096).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("--n \"9000\"") && e.contains("2..=4096"), "{e}");
        assert_eq!(a.choice("normals", &["smooth", "flat"]).ok(), Some("flat"));
        assert_eq!(a.choice("absent", &["smooth", "flat"]).ok(), Some("smooth"));
        assert!(a.choice("grid", &["smooth", "flat"]).is_err());
    }

    #[test]
    fn extra_options_are_collected() {
        let a = Args::parse_with(["--scene".to_string(), "triangle".to_string()], &["scene"]).ok();
        assert_eq!(a.as_ref().and_then(|a| a.extra("scene")), Some("triangle"));
    }
}
