//! MTL material libraries: read for tobj as an OBJ names them (confined to the model's folder,
//! bounded by the load's limits), and their materials turned into [`MaterialData`] with every
//! texture path resolved under the same confinement. Texture statements (`map_Kd -s 2 2 1
//! wood.png`) are split here into options (the MTL spec's, with their argument counts) and the
//! file name, which may contain spaces; the option lucerna uses is `-bm`, the bump (normal map)
//! multiplier.

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::file::{self, FileError};
use super::limits::Budget;
use super::obj::MaterialData;
use super::obj_text::{census, decode, material_statement_line};
use super::reference::Confinement;
use crate::error::{Error, Result};

/// Bytes one parsed material may take: tobj's `Material` (its strings and parameter map) and
/// lucerna's `MaterialData`. Only the materials a mesh uses become GPU objects.
const MATERIAL_BYTES: u64 = 768;

/// The material libraries of one OBJ load, read as tobj asks for them.
pub(crate) struct Libraries<'a> {
    /// The OBJ file.
    model: &'a Path,
    confinement: &'a Confinement,
    /// The line of each `mtllib` statement, in order (tobj asks in the same order).
    lines: Vec<usize>,
    /// How many tobj has asked for.
    asked: usize,
    /// Those read, in the order tobj appended their materials.
    read: Vec<Library>,
    /// The first failure that ends the load (tobj only hears that a library failed).
    failure: Option<Error>,
}

/// One library read.
struct Library {
    /// Where it is (canonical).
    path: PathBuf,
    /// Its text, for the lines of statements.
    text: String,
    /// How many materials tobj made from it.
    materials: usize,
}

impl<'a> Libraries<'a> {
    /// The libraries of `model`, whose `mtllib` statements are on `lines`.
    pub fn new(model: &'a Path, confinement: &'a Confinement, lines: Vec<usize>) -> Self {
        Libraries { model, confinement, lines, asked: 0, read: Vec::new(), failure: None }
    }

    /// What tobj's material loader returns for the `mtllib` naming `reference`: the library
    /// parsed, or a failure (a missing file is a warning, and the model loads with default
    /// materials; anything else ends the load, as [`Libraries::materials`] reports).
    pub fn load(&mut self, reference: &Path, budget: &mut Budget) -> tobj::MTLLoadResult {
        let line = self.lines.get(self.asked).copied();
        self.asked += 1;
        if self.failure.is_some() {
            return Err(tobj::LoadError::OpenFileFailed); // the load has failed: read no more
        }
        let at = line.map_or_else(|| "mtllib".to_string(), |l| format!("line {l} (mtllib)"));
        let raw = reference.to_string_lossy();
        let fail = |this: &mut Self, e: Error| {
            this.failure.get_or_insert(e);
            Err(tobj::LoadError::OpenFileFailed)
        };
        let path = match self.confinement.resolve(self.confinement.folder(), &normalize_path(&raw)) {
            Ok(path) => path,
            Err(reason) => {
                let refused = Error::Reference { model: self.model.to_path_buf(), at, reference: raw.into_owned(), reason };
                return fail(self, refused);
            }
        };
        // Named again: its materials are tobj's already (by name), so nothing is added.
        if self.read.iter().any(|library| library.path == path) {
            return Ok((Vec::new(), std::collections::HashMap::new()));
        }
        let bytes = match file::read(&path, budget) {
            Ok(bytes) => bytes,
            Err(FileError::Io(e)) => {
                log::warn!("{}: material library {}: {e}; using default materials", self.model.display(), path.display());
                return Err(tobj::LoadError::OpenFileFailed);
            }
            Err(FileError::Limit(over)) => return fail(self, over.into_error(self.model, at)),
            Err(other) => {
                let e = Error::Model { path: self.model.to_path_buf(), line, reason: format!("mtllib {raw}: {}", other.reason(&path)) };
                return fail(self, e);
            }
        };
        let text = decode(&bytes).into_owned();
        let materials = census(&text).materials;
        let charged = budget.decoded(|| format!("{}'s {materials} materials, parsed", path.display()), materials * MATERIAL_BYTES);
        if let Err(over) = charged {
            return fail(self, over.into_error(self.model, at));
        }
        let text = match complete_colours(&text) {
            Ok(completed) => completed.into_owned(),
            Err((line, reason)) => return fail(self, Error::Model { path: path.clone(), line: Some(line), reason }),
        };
        let result = tobj::load_mtl_buf(&mut text.as_bytes());
        if let Ok((list, _)) = &result {
            self.read.push(Library { path, text, materials: list.len() });
        }
        result
    }

    /// tobj's merged materials as [`MaterialData`], each texture path resolved against its own
    /// library's folder and confined; or the failure that ended the load.
    pub fn materials(self, merged: &[tobj::Material]) -> Result<Vec<MaterialData>> {
        if let Some(failure) = self.failure {
            return Err(failure);
        }
        let mut out = Vec::with_capacity(merged.len());
        let mut materials = merged.iter();
        for library in &self.read {
            for m in materials.by_ref().take(library.materials) {
                out.push(convert(m, library, self.model, self.confinement)?);
            }
        }
        Ok(out)
    }
}

/// A material of `library`; a malformed texture statement fails naming the library, the line
/// and the statement, a refused texture path names the model and where it is named.
fn convert(m: &tobj::Material, library: &Library, model: &Path, confinement: &Confinement) -> Result<MaterialData> {
    let folder = library.path.parent().unwrap_or(Path::new(""));
    let file_name = library.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    // Lines are looked for only when there is an error to place: a scan of the library each.
    let line = |keywords: &[&str]| material_statement_line(&library.text, &m.name, keywords);
    let statement = |keywords: &'static [&'static str], t: Option<&String>| -> Result<Option<(MapStatement, &'static [&'static str])>> {
        match t.map(|s| s.trim()).filter(|s| !s.is_empty()) {
            None => Ok(None),
            Some(text) => parse_map_statement(text).map(|s| Some((s, keywords))).map_err(|why| Error::Model {
                path: library.path.clone(),
                line: line(keywords),
                reason: format!("material {}: {} {text}: {why}", m.name, keywords[0]),
            }),
        }
    };
    let resolve = |keyword: &str, found: Option<(MapStatement, &[&str])>| -> Result<Option<(PathBuf, f32)>> {
        let Some((s, keywords)) = found else { return Ok(None) };
        match confinement.resolve(folder, &normalize_path(&s.file)) {
            Ok(path) => Ok(Some((path, s.bump_multiplier))),
            Err(reason) => {
                let at = line(keywords).map_or_else(|| format!("{file_name} ({keyword})"), |l| format!("{file_name} line {l} ({keyword})"));
                Err(Error::Reference { model: model.to_path_buf(), at, reference: s.file, reason })
            }
        }
    };
    let map = |keywords: &'static [&'static str], t: Option<&String>| -> Result<Option<PathBuf>> {
        Ok(resolve(keywords[0], statement(keywords, t)?)?.map(|(p, _)| p))
    };
    // `norm` is the normal map's own keyword; exporters (Blender among them) write map_Bump.
    let normal = match m.unknown_param.get("norm") {
        Some(n) => resolve("norm", statement(&["norm"], Some(n))?)?,
        None => resolve("map_Bump", statement(&["map_Bump", "map_bump", "bump"], m.normal_texture.as_ref())?)?,
    };
    let d = MaterialData::default();
    Ok(MaterialData {
        name: m.name.clone(),
        diffuse: m.diffuse.map(Vec3::from).unwrap_or(d.diffuse),
        specular: m.specular.map(Vec3::from).unwrap_or(d.specular),
        shininess: m.shininess.filter(|s| s.is_finite() && *s > 0.0).unwrap_or(d.shininess),
        alpha: m.dissolve.filter(|a| a.is_finite()).map(|a| a.clamp(0.0, 1.0)).unwrap_or(1.0),
        diffuse_map: map(&["map_Kd"], m.diffuse_texture.as_ref())?,
        specular_map: map(&["map_Ks"], m.specular_texture.as_ref())?,
        normal_scale: normal.as_ref().map_or(1.0, |(_, scale)| *scale),
        normal_map: normal.map(|(p, _)| p),
        emissive: m.emissive.map(Vec3::from).filter(|e| e.is_finite()).unwrap_or(d.emissive),
        emissive_map: map(&["map_Ke"], m.unknown_param.get("map_Ke"))?,
    })
}

/// Colour statements (`Ka`, `Kd`, `Ks`, `Ke`) of one number written out as three, as the MTL
/// spec reads them (`Kd 0.5` is grey); one of two numbers, or none, is an error naming its line
/// (tobj 4.0.5 panics on either). Other forms (`Kd spectral f.rfl`) are tobj's to refuse.
fn complete_colours(text: &str) -> Result<std::borrow::Cow<'_, str>, (usize, String)> {
    fn short(line: &str) -> Option<(&str, Vec<&str>)> {
        let mut words = line.split_whitespace();
        let keyword = words.next().filter(|k| matches!(*k, "Ka" | "Kd" | "Ks" | "Ke"))?;
        let numbers: Vec<&str> = words.take(3).collect();
        (numbers.len() < 3 && numbers.iter().all(|w| w.parse::<f32>().is_ok())).then_some((keyword, numbers))
    }
    if !text.lines().any(|l| short(l).is_some()) {
        return Ok(std::borrow::Cow::Borrowed(text));
    }
    let mut out = String::with_capacity(text.len() + 64);
    for (i, line) in text.lines().enumerate() {
        match short(line) {
            Some((keyword, numbers)) if numbers.len() == 1 => out.push_str(&format!("{keyword} {0} {0} {0}", numbers[0])),
            Some((keyword, numbers)) => {
                return Err((i + 1, format!("`{}`: {keyword} is 1 number (grey) or 3 (r g b), not {}", line.trim(), numbers.len())));
            }
            None => out.push_str(line),
        }
        out.push('\n');
    }
    Ok(std::borrow::Cow::Owned(out))
}

/// Backslashes become slashes; surrounding whitespace goes.
pub(crate) fn normalize_path(raw: &str) -> String {
    raw.trim().replace('\\', "/")
}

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
    fn one_number_colours_are_grey_and_two_or_none_are_errors_naming_the_line() {
        assert_eq!(complete_colours("newmtl a\nKd 0.5\nKs 1 0 0\n").unwrap(), "newmtl a\nKd 0.5 0.5 0.5\nKs 1 0 0\n");
        assert!(matches!(complete_colours("Kd 1 0 0\nKe spectral x.rfl\n"), Ok(std::borrow::Cow::Borrowed(_))));
        assert_eq!(
            complete_colours("newmtl a\n\nKa 0.1 0.2\n"),
            Err((3, "`Ka 0.1 0.2`: Ka is 1 number (grey) or 3 (r g b), not 2".into()))
        );
        assert_eq!(complete_colours("Ke\n").unwrap_err().0, 1);
    }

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
