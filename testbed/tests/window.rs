//! The testbed used as a person uses it: in a window on a virtual X server (Xvfb), four
//! clicks and a drag sent with xdotool, a vertex grabbed and pulled, a screenshot taken
//! from the X server, and the cuts and pieces read back from the state file the testbed
//! writes every frame. Needs Xvfb, xdotool and xwd (Debian's xvfb, xdotool, x11-apps);
//! without them the test says so and passes, except under CI, where `.ci/run` installs
//! them and their absence fails it.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

use serde_json::Value;

/// Longest a step of the test waits for the testbed to show its effect (a shared,
/// noisy machine: generous).
const PATIENCE: Duration = Duration::from_secs(60);

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// A process killed when the test ends, however it ends.
struct Guard(Child);

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_display() -> u32 {
    (90..200)
        .find(|n| {
            !Path::new(&format!("/tmp/.X{n}-lock")).exists()
                && !Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
        })
        .expect("a free X display number")
}

fn wait_for<T>(what: &str, mut probe: impl FnMut() -> Option<T>) -> T {
    let start = Instant::now();
    loop {
        if let Some(v) = probe() {
            return v;
        }
        assert!(start.elapsed() < PATIENCE, "gave up waiting for {what}");
        sleep(Duration::from_millis(50));
    }
}

fn state(path: &Path) -> Option<Value> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

struct Display {
    name: String,
}

impl Display {
    fn xdotool(&self, args: &[&str]) -> String {
        let out = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &self.name)
            .output()
            .expect("xdotool runs");
        assert!(out.status.success(), "xdotool {args:?}: {out:?}");
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Press and release a button as a hand does: held a fifth of a second, so a frame
    /// of the testbed sees it down (it polls the button once a frame, and a press and
    /// release between two polls would be lost, as for a person clicking that fast).
    fn click(&self, window: &str, x: f64, y: f64, button: &str) {
        self.xdotool(&["mousemove", "--window", window, &px(x), &px(y)]);
        sleep(Duration::from_millis(120));
        self.xdotool(&["mousedown", button]);
        sleep(Duration::from_millis(200));
        self.xdotool(&["mouseup", button]);
        sleep(Duration::from_millis(120));
    }

    /// Hold `button` and move from `from` to `to` over `moves` moves.
    fn drag(&self, window: &str, from: [f64; 2], to: [f64; 2], button: &str, moves: usize) {
        self.xdotool(&["mousemove", "--window", window, &px(from[0]), &px(from[1])]);
        sleep(Duration::from_millis(120));
        self.xdotool(&["mousedown", button]);
        for k in 1..=moves {
            let s = k as f64 / moves as f64;
            let (x, y) = (
                from[0] + (to[0] - from[0]) * s,
                from[1] + (to[1] - from[1]) * s,
            );
            self.xdotool(&["mousemove", "--window", window, &px(x), &px(y)]);
            sleep(Duration::from_millis(40));
        }
        sleep(Duration::from_millis(120));
        self.xdotool(&["mouseup", button]);
        sleep(Duration::from_millis(120));
    }

    fn key(&self, window: &str, key: &str) {
        // No window manager runs on the virtual server: give the window the focus, then
        // type through XTEST as a keyboard would.
        self.xdotool(&["windowfocus", window]);
        sleep(Duration::from_millis(100));
        self.xdotool(&["keydown", key]);
        sleep(Duration::from_millis(120));
        self.xdotool(&["keyup", key]);
    }
}

fn px(v: f64) -> String {
    format!("{}", v.round() as i64)
}

fn number(state: &Value, key: &str) -> f64 {
    state[key]
        .as_f64()
        .unwrap_or_else(|| panic!("state has no number {key}: {state}"))
}

#[test]
fn clicks_and_a_drag_cut_the_sheet_in_a_window() {
    let tools = ["Xvfb", "xdotool", "xwd"];
    if let Some(missing) = tools.iter().find(|t| !have(t)) {
        assert!(
            std::env::var_os("CI").is_none(),
            "{missing} is missing: .ci/run installs xvfb, xdotool and x11-apps"
        );
        eprintln!("skipped: {missing} is not installed (apt-get install xvfb xdotool x11-apps)");
        return;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window-test");
    std::fs::create_dir_all(&dir).unwrap();
    let state_path = dir.join("state.json");
    let _ = std::fs::remove_file(&state_path);

    let n = free_display();
    let display = Display {
        name: format!(":{n}"),
    };
    let _xvfb = Guard(
        Command::new("Xvfb")
            .args([
                &display.name,
                "-screen",
                "0",
                "1024x768x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb starts"),
    );
    wait_for("the X server", || {
        Path::new(&format!("/tmp/.X11-unix/X{n}"))
            .exists()
            .then_some(())
    });
    let testbed = Command::new(env!("CARGO_BIN_EXE_incise-testbed"))
        .args(["--size", "800x600", "--state"])
        .arg(&state_path)
        .arg("--screenshot")
        .arg(dir.join("key-screenshot.png"))
        .env("DISPLAY", &display.name)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the testbed starts");
    let mut testbed = Guard(testbed);
    let window = wait_for("the window", || {
        let out = Command::new("xdotool")
            .args(["search", "--name", "incise testbed"])
            .env("DISPLAY", &display.name)
            .output()
            .ok()?;
        let id = String::from_utf8_lossy(&out.stdout)
            .lines()
            .next()?
            .to_string();
        (!id.is_empty()).then_some(id)
    });
    wait_for("frames drawn", || {
        state(&state_path).filter(|s| number(s, "frame") >= 10.0)
    });
    // The sheet swings down as it falls, and on a loaded machine the clicks below take
    // long enough for it to swing out from under them (a cut that crossed nothing):
    // paused, it stays where its screen box says while the cuts are drawn.
    display.key(&window, "space");
    let opened = wait_for("the pause", || {
        state(&state_path).filter(|s| s["paused"] == true)
    });
    assert_eq!(opened["pieces"], 1);
    let b = opened["screen_box"]
        .as_array()
        .expect("the sheet is in view");
    let b: Vec<f64> = b.iter().map(|v| v.as_f64().unwrap()).collect();
    let (width, height) = (b[2] - b[0], b[3] - b[1]);
    assert!(
        width > 100.0 && height > 100.0,
        "the sheet fills part of the window: {b:?}"
    );

    // Four clicks across the whole sheet, two thirds of the way down: a Bézier cut
    // through the camera that takes the bottom off.
    let y = b[1] + 0.7 * height;
    for (k, dy) in [0.0, -30.0, 30.0, 0.0].iter().enumerate() {
        let x = b[0] - 40.0 + (width + 80.0) * k as f64 / 3.0;
        display.click(&window, x, y + dy, "1");
    }
    let clicked = wait_for("the four-click cut", || {
        state(&state_path).filter(|s| number(s, "cuts") >= 1.0)
    });
    assert_eq!(clicked["pieces"], 2, "the bottom is cut off: {clicked}");
    assert_eq!(clicked["last_cut"]["pieces"], 2);
    assert_eq!(clicked["clicks"], 0);
    assert_eq!(clicked["conformal"], true);
    let clicked_cracks = number(&clicked, "crack_edges");

    // A drag from beside the sheet to its middle, a third of the way down: a partial
    // cut that grows as the mouse moves (no new piece).
    let y = b[1] + 0.3 * height;
    display.drag(
        &window,
        [b[0] - 40.0, y],
        [b[0] + 0.5 * width, y + 10.0],
        "1",
        30,
    );
    let dragged = wait_for("the drag cut", || {
        state(&state_path).filter(|s| number(s, "cuts") >= 2.0)
    });
    assert_eq!(dragged["pieces"], 2, "a partial cut: {dragged}");
    assert_eq!(dragged["cuts_in_progress"], 0);
    assert_eq!(dragged["conformal"], true);
    assert!(
        number(&dragged, "crack_edges") > clicked_cracks + 10.0,
        "the drag opened a crack: {dragged}"
    );

    // Running again: a right-drag grabs the sheet near its top and pulls; letting go
    // lets go.
    display.key(&window, "space");
    wait_for("the sheet to run again", || {
        state(&state_path).filter(|s| s["paused"] == false)
    });
    let top = [b[0] + 0.5 * width, b[1] + 0.15 * height];
    display.xdotool(&["mousemove", "--window", &window, &px(top[0]), &px(top[1])]);
    sleep(Duration::from_millis(120));
    display.xdotool(&["mousedown", "3"]);
    wait_for("the grab", || {
        state(&state_path).filter(|s| s["grabbing"] == true)
    });
    display.xdotool(&[
        "mousemove",
        "--window",
        &window,
        &px(top[0] + 60.0),
        &px(top[1]),
    ]);
    sleep(Duration::from_millis(300));
    display.xdotool(&["mouseup", "3"]);
    wait_for("the release", || {
        state(&state_path).filter(|s| s["grabbing"] == false)
    });

    // The screen as the X server shows it.
    sleep(Duration::from_millis(500));
    let shot = dir.join("testbed.png");
    let xwd = Command::new("xwd")
        .args(["-root", "-silent", "-display", &display.name])
        .output()
        .expect("xwd runs");
    assert!(xwd.status.success(), "xwd: {xwd:?}");
    let geometry = display.xdotool(&["getwindowgeometry", &window]);
    let at = geometry_position(&geometry);
    let (pixels, w, h) = decode_xwd(&xwd.stdout).expect("an xwd image");
    let crop = crop(&pixels, w, h, at, [800, 600]);
    save_png(&crop, 800, 600, &shot);
    println!("screenshot: {}", shot.display());
    // The window shows the sheet (its checkerboard) and the crack (red).
    let near = |c: u32, r: u32, g: u32, b: u32| {
        let d = |shift: u32, v: u32| ((c >> shift) & 0xff).abs_diff(v);
        d(16, r) < 40 && d(8, g) < 40 && d(0, b) < 40
    };
    let checker = crop.iter().filter(|&&c| {
        let (r, g, b) = ((c >> 16) & 0xff, (c >> 8) & 0xff, c & 0xff);
        r > g + 40 && g > b // the orange squares, at any shade
    });
    assert!(checker.count() > 5_000, "the sheet is on screen");
    let red = crop.iter().filter(|&&c| near(c, 215, 25, 35)).count();
    assert!(red > 50, "the crack is highlighted: {red} red pixels");

    // The screenshot key writes the testbed's own frame; escape closes it cleanly.
    display.key(&window, "p");
    wait_for("the key's screenshot", || {
        dir.join("key-screenshot.png").exists().then_some(())
    });
    display.key(&window, "Escape");
    let status = wait_for("the testbed to close", || {
        testbed.0.try_wait().ok().flatten()
    });
    assert!(status.success(), "the testbed exits cleanly: {status}");
    let mut out = String::new();
    use std::io::Read;
    testbed
        .0
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    assert!(out.contains("2 cuts, 2 pieces"), "its summary: {out}");
}

fn geometry_position(geometry: &str) -> [usize; 2] {
    let line = geometry
        .lines()
        .find_map(|l| l.trim().strip_prefix("Position:"))
        .expect("a position");
    let xy = line.split_whitespace().next().unwrap();
    let (x, y) = xy.split_once(',').unwrap();
    [x.parse().unwrap(), y.parse().unwrap()]
}

/// An XWD screen dump (what `xwd` writes): a big-endian header, the window name, a
/// colour map, then the pixels, as 0RGB.
fn decode_xwd(data: &[u8]) -> Option<(Vec<u32>, usize, usize)> {
    let word = |i: usize| -> Option<u32> {
        Some(u32::from_be_bytes(
            data.get(4 * i..4 * i + 4)?.try_into().ok()?,
        ))
    };
    let header_size = word(0)? as usize;
    let (width, height) = (word(4)? as usize, word(5)? as usize);
    let byte_order = word(7)?;
    let bits_per_pixel = word(11)?;
    let bytes_per_line = word(12)? as usize;
    let (red, green, blue) = (word(14)?, word(15)?, word(16)?);
    let colours = word(19)? as usize;
    if bits_per_pixel != 32 {
        return None;
    }
    let start = header_size + 12 * colours;
    let channel = |v: u32, mask: u32| -> u32 {
        if mask == 0 {
            return 0;
        }
        (v & mask) >> mask.trailing_zeros()
    };
    let mut pixels = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            let i = start + y * bytes_per_line + 4 * x;
            let b: [u8; 4] = data.get(i..i + 4)?.try_into().ok()?;
            let v = if byte_order == 0 {
                u32::from_le_bytes(b)
            } else {
                u32::from_be_bytes(b)
            };
            pixels.push((channel(v, red) << 16) | (channel(v, green) << 8) | channel(v, blue));
        }
    }
    Some((pixels, width, height))
}

fn crop(pixels: &[u32], w: usize, h: usize, at: [usize; 2], size: [usize; 2]) -> Vec<u32> {
    let mut out = vec![0; size[0] * size[1]];
    for y in 0..size[1] {
        for x in 0..size[0] {
            let (sx, sy) = (at[0] + x, at[1] + y);
            if sx < w && sy < h {
                out[y * size[0] + x] = pixels[sy * w + sx];
            }
        }
    }
    out
}

fn save_png(pixels: &[u32], w: usize, h: usize, path: &Path) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut encoder = png::Encoder::new(file, w as u32, h as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().unwrap();
    let bytes: Vec<u8> = pixels
        .iter()
        .flat_map(|c| [(c >> 16) as u8, (c >> 8) as u8, *c as u8])
        .collect();
    writer.write_image_data(&bytes).unwrap();
}
