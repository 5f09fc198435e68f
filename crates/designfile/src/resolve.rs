//! Resolution of the files a design refers to: paths relative to the design file's folder,
//! the mesh of a `gmsh` geometry (read, and the set names checked against its groups), the
//! points of the curved, honeycomb and Gmsh shells (checked in 3D against the mesh), the
//! director file of `actuation.director_file` ([`crate::director`]), the pattern file of a
//! `file` illumination (read and checked against the mesh, [`crate::pattern`]).

use std::path::{Path, PathBuf};

use crate::error::DesignError;
use crate::pattern::read_pattern_csv;
use crate::schema::{Design, Geometry, Illumination};

impl Design {
    /// The folder relative paths of the design are resolved against.
    pub fn base_dir(&self) -> PathBuf {
        match self.source.as_ref().and_then(|s| s.parent()) {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// `p` resolved against the design file's folder (absolute paths stay as they are).
    pub fn resolve(&self, p: &Path) -> PathBuf {
        self.base_dir().join(p)
    }

    /// The resolved path of a `file` illumination.
    pub fn illumination_file(&self) -> Option<PathBuf> {
        match &self.illumination {
            Illumination::File { path } => Some(self.resolve(path)),
            _ => None,
        }
    }
}

/// The resolution of a validated design read from `file`: `file` becomes its source, against
/// whose folder its relative paths resolve, and the pattern file of a `file` illumination is
/// read, which must hold one level in [0, 1] per element of the mesh.
pub(crate) fn resolve(mut design: Design, file: &Path) -> Result<Design, DesignError> {
    design.source = Some(file.to_path_buf());
    if let Geometry::Gmsh { path, imported, .. } = &mut design.geometry {
        let resolved = file.parent().unwrap_or(Path::new("")).join(&*path);
        match lce_gmsh::read_msh(&resolved) {
            Ok(m) => imported.0 = Some(std::sync::Arc::new(m.mesh)),
            Err(e) => {
                return Err(DesignError::Invalid {
                    file: file.to_path_buf(),
                    field: "geometry.path".into(),
                    msg: format!(
                    "cannot use the Gmsh mesh {} (paths are relative to the design's folder): {e}",
                    resolved.display()
                ),
                })
            }
        }
        let nodes = design.geometry.node_set_names().unwrap_or_default();
        let elements = design.geometry.element_set_names().unwrap_or_default();
        crate::validate::set_names(&design, file, &nodes, &elements, true)?;
    }
    if !design.geometry.is_structured() {
        crate::points::on_mesh(&design, file)?;
    }
    // the director per element of the light's actuation or of the thermal section (a
    // validated design gives at most one of them)
    let director_file = match (&design.actuation.director_file, &design.thermal) {
        (Some(path), _) => Some((path.clone(), "actuation.director_file")),
        (None, Some(t)) => t
            .director_file
            .clone()
            .map(|path| (path, "thermal.director_file")),
        (None, None) => None,
    };
    if let Some((path, field)) = director_file {
        let invalid = |field: &str, msg: String| DesignError::Invalid {
            file: file.to_path_buf(),
            field: field.into(),
            msg,
        };
        let mesh = design
            .shell_mesh()
            .map_err(|msg| invalid("geometry", msg))?;
        let resolved = file.parent().unwrap_or(Path::new("")).join(path);
        let directors = crate::director::read_director_csv(&resolved, &mesh).map_err(|e| {
            invalid(
                field,
                format!(
                    "cannot use the director file (paths are relative to the design's folder): {e}"
                ),
            )
        })?;
        design.actuation.cell_directors.0 = Some(std::sync::Arc::new(directors));
    }
    if let Illumination::File { path } = &design.illumination {
        // the design's folder (empty in the working folder) joined with the path, which
        // replaces it when absolute
        let resolved = file.parent().unwrap_or(Path::new("")).join(path);
        if let Err(e) = read_pattern_csv(&resolved, design.n_elements()) {
            return Err(DesignError::Invalid {
                file: file.to_path_buf(),
                field: "illumination.path".into(),
                msg: format!(
                    "cannot use the pattern file (paths are relative to the design's folder): {e}"
                ),
            });
        }
    }
    Ok(design)
}

/// The text of a design or pattern file; an error naming the file when it cannot be read.
pub fn read_text(path: &Path) -> Result<String, DesignError> {
    std::fs::read_to_string(path).map_err(|e| DesignError::Io {
        file: path.to_path_buf(),
        source: e,
    })
}
