//! Pictures of a run: frames redrawn from a recorded [`Trajectory`] by
//! MuJoCo's own renderer, offscreen, then written as a PNG contact sheet or
//! an MP4.
//!
//! The renderer is mujoco-rs's (cargo feature `video`, on by default): an
//! EGL context on the first EGL device that gives one — a GPU, or Mesa's
//! software rasteriser (Debian's `libegl1` and `libegl-mesa0`) on a machine
//! without one. Frames are drawn after the run from the recorded joint
//! positions, so rendering never slows the planner down. MP4 goes through
//! an `ffmpeg` on `PATH`; the contact sheet needs nothing else.

use std::path::Path;

use super::MpcError;
use crate::envs::mujoco::{MujocoRobot, Trajectory};

/// Why frames could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    /// This build has no renderer.
    #[error("this lingo was built without the `video` feature (mujoco-rs's renderer)")]
    NotBuilt,
    /// The frames asked for do not fit the model's offscreen buffer.
    #[error("{width}x{height} frames are larger than the {robot} model's offscreen buffer ({max_width}x{max_height})")]
    TooLarge {
        /// Asked width.
        width: usize,
        /// Asked height.
        height: usize,
        /// The robot.
        robot: &'static str,
        /// The buffer's width.
        max_width: usize,
        /// The buffer's height.
        max_height: usize,
    },
    /// No EGL context could be made.
    #[error("no offscreen renderer on this machine ({0}); it needs EGL with a GPU or Mesa's software driver (Debian: libegl1 libegl-mesa0)")]
    NoRenderer(String),
    /// A recorded row does not fit the model.
    #[error("row {row} has {recorded} joint positions, the model {model}")]
    RowMismatch {
        /// The row.
        row: usize,
        /// Its joint positions.
        recorded: usize,
        /// The model's.
        model: usize,
    },
    /// The renderer failed on a frame.
    #[error("rendering: {0}")]
    Render(String),
    /// Nothing to write.
    #[error("no frames to write")]
    NoFrames,
    /// The PNG could not be written.
    #[error("writing {path}: {source}")]
    Png {
        /// Where.
        path: std::path::PathBuf,
        /// Why.
        source: image::ImageError,
    },
    /// MP4 needs ffmpeg.
    #[error("writing {0} needs ffmpeg on PATH (Debian: ffmpeg); a .png path writes a contact sheet of frames instead")]
    NoFfmpeg(std::path::PathBuf),
    /// ffmpeg could not be run or failed.
    #[error("ffmpeg failed writing {path}: {message}")]
    Ffmpeg {
        /// Where.
        path: std::path::PathBuf,
        /// ffmpeg's message.
        message: String,
    },
}

/// Frame size and timing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VideoSettings {
    /// Frame width in pixels.
    pub width: usize,
    /// Frame height in pixels.
    pub height: usize,
}

impl Default for VideoSettings {
    fn default() -> Self {
        VideoSettings {
            width: 320,
            height: 240,
        }
    }
}

/// Rendered frames: RGB, 8 bits per channel, rows top to bottom.
#[derive(Clone, Debug, Default)]
pub struct Frames {
    /// Frame width in pixels.
    pub width: usize,
    /// Frame height in pixels.
    pub height: usize,
    /// Simulated time of each frame (s).
    pub times: Vec<f64>,
    /// Each frame's pixels, `width * height * 3` bytes.
    pub pixels: Vec<Vec<u8>>,
}

/// Indices of the rows nearest to `count` instants evenly spread over the
/// run, first and last row included.
pub fn evenly_spaced(traj: &Trajectory, count: usize) -> Vec<usize> {
    let n = traj.rows.len();
    match (n, count) {
        (0, _) | (_, 0) => Vec::new(),
        (_, 1) => vec![n - 1],
        _ => {
            let mut picks: Vec<usize> = (0..count)
                .map(|i| (i as f64 * (n - 1) as f64 / (count - 1) as f64).round() as usize)
                .collect();
            picks.dedup();
            picks
        }
    }
}

/// Indices of the rows at `fps` frames per simulated second, from the
/// first row on.
pub fn at_rate(traj: &Trajectory, fps: f64) -> Vec<usize> {
    let mut picks = Vec::new();
    let mut next = traj.rows.first().map_or(0.0, |r| r.time);
    for (i, row) in traj.rows.iter().enumerate() {
        if row.time + 1e-9 >= next {
            picks.push(i);
            next += 1.0 / fps;
        }
    }
    picks
}

/// Redraw the rows `picks` of `traj` from the robot's camera.
#[cfg(feature = "video")]
pub fn render(
    robot: &dyn MujocoRobot,
    traj: &Trajectory,
    picks: &[usize],
    settings: VideoSettings,
) -> Result<Frames, MpcError> {
    use crate::envs::mujoco::MujocoError;
    use mujoco_rs::prelude::{MjData, MjtObjBase, MjvCamera};
    use mujoco_rs::renderer::{MjRenderer, RendererError};

    let model = robot.load()?;
    let view = robot.camera();
    let camera = match view.track {
        Some(body) => {
            let id =
                model
                    .name_to_id(MjtObjBase::mjOBJ_BODY, body)
                    .ok_or(MujocoError::UnknownName {
                        robot: robot.name(),
                        kind: "body",
                        name: body.to_string(),
                    })?;
            MjvCamera::new_tracking(id)
        }
        None => MjvCamera::new_free(&model),
    };
    let camera = MjvCamera {
        lookat: if view.track.is_some() {
            camera.lookat
        } else {
            view.lookat
        },
        distance: view.distance,
        azimuth: view.azimuth,
        elevation: view.elevation,
        ..camera
    };
    let global = &model.vis().global;
    let (max_w, max_h) = (global.offwidth as usize, global.offheight as usize);
    if settings.width > max_w || settings.height > max_h {
        return Err(VideoError::TooLarge {
            width: settings.width,
            height: settings.height,
            robot: robot.name(),
            max_width: max_w,
            max_height: max_h,
        }
        .into());
    }
    let mut renderer = MjRenderer::builder()
        .width(settings.width as u32)
        .height(settings.height as u32)
        .camera(camera)
        .build(&model)
        .map_err(|e| VideoError::NoRenderer(e.to_string()))?;
    let mut data = MjData::new(&model);
    let mut frames = Frames {
        width: settings.width,
        height: settings.height,
        ..Frames::default()
    };
    for &i in picks {
        let row = &traj.rows[i];
        if row.qpos.len() != data.qpos().len() {
            return Err(VideoError::RowMismatch {
                row: i,
                recorded: row.qpos.len(),
                model: data.qpos().len(),
            }
            .into());
        }
        data.qpos_mut().copy_from_slice(&row.qpos);
        data.forward();
        let failed = |e: RendererError| VideoError::Render(e.to_string());
        renderer.sync_data(&mut data).map_err(failed)?;
        renderer.render().map_err(failed)?;
        let rgb = renderer
            .rgb_flat()
            .ok_or_else(|| VideoError::Render("the renderer kept no RGB buffer".into()))?;
        frames.times.push(row.time);
        frames.pixels.push(rgb.to_vec());
    }
    Ok(frames)
}

/// Without the `video` feature there is no renderer; the error says so.
#[cfg(not(feature = "video"))]
pub fn render(
    _robot: &dyn MujocoRobot,
    _traj: &Trajectory,
    _picks: &[usize],
    _settings: VideoSettings,
) -> Result<Frames, MpcError> {
    Err(VideoError::NotBuilt.into())
}

/// Height of the caption strip under each frame of a contact sheet: the
/// 8-pixel glyphs drawn at twice their size, with 4 pixels above and below.
const CAPTION_HEIGHT: usize = 24;

/// Lay `frames` out left to right, top to bottom, `columns` to a row, each
/// with its simulated time written under it (`t = 1.25 s`), and write them
/// as one PNG.
pub fn write_contact_sheet(frames: &Frames, columns: usize, path: &Path) -> Result<(), VideoError> {
    let (w, h) = (frames.width, frames.height);
    let n = frames.pixels.len();
    if n == 0 || w == 0 || h == 0 {
        return Err(VideoError::NoFrames);
    }
    let columns = columns.clamp(1, n);
    let rows = n.div_ceil(columns);
    let cell_h = h + CAPTION_HEIGHT;
    let sheet_w = columns * w;
    let mut sheet = vec![255u8; sheet_w * rows * cell_h * 3];
    for (k, frame) in frames.pixels.iter().enumerate() {
        let (x0, y0) = ((k % columns) * w, (k / columns) * cell_h);
        for y in 0..h {
            let src = &frame[y * w * 3..(y + 1) * w * 3];
            let at = ((y0 + y) * sheet_w + x0) * 3;
            sheet[at..at + w * 3].copy_from_slice(src);
        }
        if let Some(t) = frames.times.get(k) {
            let caption = format!("t = {t:.2} s");
            let text_w = caption.chars().count() * 16;
            let x = x0 + w.saturating_sub(text_w) / 2;
            draw_text(&mut sheet, sheet_w, x, y0 + h + 4, &caption);
        }
    }
    image::save_buffer(
        path,
        &sheet,
        sheet_w as u32,
        (rows * cell_h) as u32,
        image::ColorType::Rgb8,
    )
    .map_err(|source| VideoError::Png {
        path: path.to_path_buf(),
        source,
    })
}

/// Write `text` in black into an RGB image `width` pixels wide, from its
/// top-left corner `(x, y)`, with font8x8's ASCII glyphs at twice their size;
/// pixels outside the image are skipped.
fn draw_text(rgb: &mut [u8], width: usize, x: usize, y: usize, text: &str) {
    const SCALE: usize = 2;
    let height = rgb.len() / 3 / width.max(1);
    for (i, c) in text.chars().enumerate() {
        let Some(glyph) = font8x8::legacy::BASIC_LEGACY.get(c as usize) else {
            continue;
        };
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) == 0 {
                    continue;
                }
                for dy in 0..SCALE {
                    for dx in 0..SCALE {
                        let px = x + (i * 8 + col) * SCALE + dx;
                        let py = y + row * SCALE + dy;
                        if px < width && py < height {
                            let at = (py * width + px) * 3;
                            rgb[at..at + 3].fill(0);
                        }
                    }
                }
            }
        }
    }
}

/// Encode `frames` at `fps` into an MP4 with the `ffmpeg` on `PATH`.
pub fn write_mp4(frames: &Frames, fps: f64, path: &Path) -> Result<(), VideoError> {
    use std::io::Write;
    use std::process::{Command, Stdio};

    if frames.pixels.is_empty() {
        return Err(VideoError::NoFrames);
    }
    let spawned = Command::new("ffmpeg")
        .args([
            "-loglevel",
            "error",
            "-y",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
        ])
        .args(["-s", &format!("{}x{}", frames.width, frames.height)])
        .args(["-r", &format!("{fps}"), "-i", "-"])
        .args(["-pix_fmt", "yuv420p", "-vcodec", "libx264"])
        .arg(path)
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let mut child = match spawned {
        Ok(child) => child,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(VideoError::NoFfmpeg(path.to_path_buf()))
        }
        Err(e) => {
            return Err(VideoError::Ffmpeg {
                path: path.to_path_buf(),
                message: format!("starting it: {e}"),
            })
        }
    };
    let mut stdin = child.stdin.take().expect("piped");
    let written = frames.pixels.iter().try_for_each(|f| stdin.write_all(f));
    drop(stdin);
    let out = child.wait_with_output().map_err(|e| VideoError::Ffmpeg {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    if !out.status.success() || written.is_err() {
        return Err(VideoError::Ffmpeg {
            path: path.to_path_buf(),
            message: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    Ok(())
}
