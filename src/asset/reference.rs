//! Where a file that a model names may lie: the [`ReferencePolicy`], and the resolution of a
//! reference (a glTF `uri`, an OBJ `mtllib`, an MTL map) to a path the policy allows.
//!
//! A model from someone else may name `/etc/passwd`, `../../../home/me/.ssh/id_rsa`, or a file
//! beside it that is a symbolic link to either. By default (`Confined`) a reference must stay
//! inside the folder of the model being loaded once `..` and symbolic links are resolved: the
//! path is made canonical and compared with the canonical folder, component by component.
//! A file that does not exist is judged by its path alone (`..` resolved lexically); reading it
//! then fails as a missing file.

use std::path::{Component, Path, PathBuf};

/// Which files a model may name.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub enum ReferencePolicy {
    /// Only files inside the folder of the model being loaded, after `..` and symbolic links
    /// are resolved; no absolute paths, no `file://` URIs. The default: right for files from
    /// elsewhere.
    #[default]
    Confined,
    /// Files inside the model's folder or inside one of these folders (an absolute path, or a
    /// `..` climbing out, is allowed when it lands in one): a shared texture library, say.
    Within(Vec<PathBuf>),
    /// Any file the process can read: for files the app trusts.
    Anywhere,
}

/// The folders one load may read from, made canonical once when it starts.
#[derive(Debug, Clone)]
pub(crate) struct Confinement {
    /// The model's folder (canonical when it exists).
    folder: PathBuf,
    /// Every folder allowed, canonical; `None`: anywhere.
    allowed: Option<Vec<PathBuf>>,
    /// Whether an absolute path may be named at all (it must still land in `allowed`).
    absolute: bool,
}

impl Confinement {
    /// The confinement of a load of a model in `folder` under `policy`.
    pub fn new(folder: &Path, policy: &ReferencePolicy) -> Self {
        let folder = canonical_folder(folder);
        let allowed = match policy {
            ReferencePolicy::Confined => Some(vec![folder.clone()]),
            ReferencePolicy::Within(roots) => {
                Some(std::iter::once(folder.clone()).chain(roots.iter().map(|r| canonical_folder(r))).collect())
            }
            ReferencePolicy::Anywhere => None,
        };
        let absolute = !matches!(policy, ReferencePolicy::Confined);
        Confinement { folder, allowed, absolute }
    }

    /// The model's folder (canonical): what references of the model itself are relative to.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// Whether absolute paths (and `file://` URIs) may be named at all.
    pub fn allows_absolute(&self) -> bool {
        self.absolute
    }

    /// `reference` (a path as the file writes it, already decoded) named by a file in the
    /// folder `from`, as a path this load may read; the reason it may not otherwise, which
    /// follows the quoted reference in a message.
    pub fn resolve(&self, from: &Path, reference: &str) -> Result<PathBuf, String> {
        let Some(allowed) = &self.allowed else { return Ok(from.join(reference)) };
        let relative = Path::new(reference);
        if relative.is_absolute() && !self.allows_absolute() {
            return Err(format!("is an absolute path; {}", self.rule()));
        }
        let joined = from.join(relative);
        let inside = |p: &Path| allowed.iter().any(|root| p.starts_with(root));
        match std::fs::canonicalize(&joined) {
            Ok(target) if inside(&target) => Ok(target),
            Ok(target) => {
                let how = if inside(&lexical(&joined)) { " through a symbolic link" } else { "" };
                Err(format!("leads outside the model's folder{how} (to {}); {}", target.display(), self.rule()))
            }
            // Missing (reading it will say so): judged by its path.
            Err(_) if inside(&lexical(&joined)) => Ok(joined),
            Err(_) => Err(format!("leads outside the model's folder (to {}); {}", lexical(&joined).display(), self.rule())),
        }
    }

    /// What a model may name, for the end of a refusal.
    pub fn rule(&self) -> String {
        if self.absolute {
            format!("a model may name only files inside its folder {} or the folders of ReferencePolicy::Within", self.folder.display())
        } else {
            format!(
                "a model may name only files inside its folder {} (ReferencePolicy::Anywhere or Within lifts this for files you trust)",
                self.folder.display()
            )
        }
    }
}

/// `folder` made canonical (the current folder for an empty one); as given when it does not
/// exist.
fn canonical_folder(folder: &Path) -> PathBuf {
    let folder = if folder.as_os_str().is_empty() { Path::new(".") } else { folder };
    std::fs::canonicalize(folder).unwrap_or_else(|_| lexical(folder))
}

/// `path` with `.` dropped and each `..` taking away the component before it, without asking
/// the file system (a `..` above the root stays at the root).
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            Component::ParentDir if !out.has_root() => out.push(".."),
            Component::ParentDir => {}
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lucerna-reference-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("model/textures")).unwrap();
        std::fs::write(dir.join("model/textures/a.png"), b"a").unwrap();
        std::fs::write(dir.join("secret.txt"), b"s").unwrap();
        std::fs::canonicalize(dir).unwrap()
    }

    #[test]
    fn confined_allows_the_folder_and_refuses_every_way_out() {
        let dir = folder("confined");
        let model = dir.join("model");
        let c = Confinement::new(&model, &ReferencePolicy::Confined);
        assert_eq!(c.resolve(&model, "textures/a.png"), Ok(model.join("textures/a.png")));
        assert_eq!(c.resolve(&model.join("textures"), "../textures/./a.png"), Ok(model.join("textures/a.png")), "a .. that stays in");
        assert_eq!(c.resolve(&model, "missing.png"), Ok(model.join("missing.png")), "missing: left to the read");
        let absolute = c.resolve(&model, "/etc/passwd").unwrap_err();
        assert!(absolute.starts_with("is an absolute path; a model may name only files inside its folder"), "{absolute}");
        let up = c.resolve(&model, "../secret.txt").unwrap_err();
        assert!(up.starts_with(&format!("leads outside the model's folder (to {}); ", dir.join("secret.txt").display())), "{up}");
        assert!(up.ends_with(&format!(
            "inside its folder {} (ReferencePolicy::Anywhere or Within lifts this for files you trust)",
            model.display()
        )));
        let missing_up = c.resolve(&model, "../../../../../../../../nothing/here").unwrap_err();
        assert!(missing_up.contains("(to /nothing/here)"), "{missing_up}");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("secret.txt"), model.join("innocent.png")).unwrap();
            let link = c.resolve(&model, "innocent.png").unwrap_err();
            assert!(link.contains("through a symbolic link (to ") && link.contains("secret.txt"), "{link}");
            std::os::unix::fs::symlink(model.join("textures/a.png"), model.join("inner.png")).unwrap();
            assert_eq!(c.resolve(&model, "inner.png"), Ok(model.join("textures/a.png")), "a link that stays inside");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn within_adds_folders_and_anywhere_allows_all() {
        let dir = folder("within");
        let model = dir.join("model");
        let shared = dir.join("model/textures");
        std::fs::create_dir_all(dir.join("elsewhere")).unwrap();
        let other = Confinement::new(&dir.join("elsewhere"), &ReferencePolicy::Within(vec![shared.clone()]));
        let absolute = shared.join("a.png");
        assert_eq!(other.resolve(&dir.join("elsewhere"), &absolute.to_string_lossy()), Ok(absolute.clone()));
        assert_eq!(other.resolve(&dir.join("elsewhere"), "../model/textures/a.png"), Ok(absolute));
        assert!(other.resolve(&dir.join("elsewhere"), "../secret.txt").unwrap_err().contains("ReferencePolicy::Within"));
        let anywhere = Confinement::new(&model, &ReferencePolicy::Anywhere);
        assert_eq!(anywhere.resolve(&model, "/etc/passwd"), Ok(PathBuf::from("/etc/passwd")));
        assert!(anywhere.allows_absolute() && !Confinement::new(&model, &ReferencePolicy::Confined).allows_absolute());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn lexical_resolution_stops_at_the_root() {
        assert_eq!(lexical(Path::new("/a/b/../c/./d")), Path::new("/a/c/d"));
        assert_eq!(lexical(Path::new("/a/../../../etc")), Path::new("/etc"));
    }
}
