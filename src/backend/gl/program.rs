//! GLSL programs: compile and link with errors that name the shader and map the driver's
//! `source:line(column)` positions back to the file names `lucerna_build` recorded.

use glow::HasContext;

use crate::error::{Error, Result};

/// Compiles and links a vertex + fragment program. `name` is the pipeline's name.
///
/// # Safety
/// `gl` is current on this thread.
pub unsafe fn link(gl: &glow::Context, name: &str, vertex: (&str, &str), fragment: (&str, &str)) -> Result<glow::Program> {
    // SAFETY: the caller guarantees the context; every object made here is deleted on failure.
    unsafe {
        let program = gl.create_program().map_err(|e| Error::Gl(format!("glCreateProgram for {name}: {e}")))?;
        let mut shaders = Vec::new();
        for (stage, (file, source)) in [(glow::VERTEX_SHADER, vertex), (glow::FRAGMENT_SHADER, fragment)] {
            let compiled = compile(gl, stage, file, source);
            match compiled {
                Ok(shader) => {
                    gl.attach_shader(program, shader);
                    shaders.push(shader);
                }
                Err(e) => {
                    for s in shaders {
                        gl.delete_shader(s);
                    }
                    gl.delete_program(program);
                    return Err(e);
                }
            }
        }
        gl.link_program(program);
        let linked = gl.get_program_link_status(program);
        for s in shaders {
            gl.detach_shader(program, s);
            gl.delete_shader(s);
        }
        if !linked {
            let log = gl.get_program_info_log(program);
            gl.delete_program(program);
            return Err(Error::Shader { name: name.into(), reason: format!("GL link failed:\n{}", log.trim_end()) });
        }
        gl.object_label(glow::PROGRAM, program.0.get(), Some(name));
        Ok(program)
    }
}

/// # Safety
/// `gl` is current on this thread.
unsafe fn compile(gl: &glow::Context, stage: u32, file: &str, source: &str) -> Result<glow::Shader> {
    // SAFETY: the caller guarantees the context.
    unsafe {
        let shader = gl.create_shader(stage).map_err(|e| Error::Gl(format!("glCreateShader for {file}: {e}")))?;
        gl.shader_source(shader, source);
        gl.compile_shader(shader);
        if gl.get_shader_compile_status(shader) {
            return Ok(shader);
        }
        let log = gl.get_shader_info_log(shader);
        gl.delete_shader(shader);
        Err(Error::Shader { name: file.into(), reason: format!("GL compile failed:\n{}", map_log(source, &log).trim_end()) })
    }
}

/// Rewrites Mesa-style `N:L(C): …` positions to `file:L:C: …`, using the
/// `// lucerna-gl-files: 0=a.frag 1=include/b.glsl` table in `source`.
pub fn map_log(source: &str, log: &str) -> String {
    let files: Vec<(&str, &str)> = source
        .lines()
        .find_map(|l| l.strip_prefix("// lucerna-gl-files: "))
        .map(|table| table.split(' ').filter_map(|entry| entry.split_once('=')).collect())
        .unwrap_or_default();
    let mut out = String::new();
    for line in log.lines() {
        let mapped = (|| {
            let (number, rest) = line.split_once(':')?;
            let (line_no, rest) = rest.split_once('(')?;
            let (column, rest) = rest.split_once(')')?;
            let file = files.iter().find(|(n, _)| *n == number.trim())?.1;
            Some(format!("{file}:{line_no}:{column}{rest}"))
        })();
        out.push_str(&mapped.unwrap_or_else(|| line.to_string()));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_positions_name_the_file() {
        let source = "#version 450\n// lucerna-gl-files: 0=shaders/a.frag 1=shaders/include/b.glsl\n";
        let log = "1:12(5): error: `foo' undeclared\nsomething else\n";
        assert_eq!(map_log(source, log), "shaders/include/b.glsl:12:5: error: `foo' undeclared\nsomething else\n");
    }
}
