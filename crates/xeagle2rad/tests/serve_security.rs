//! `xeagle2rad serve` attacked over plain HTTP: where it listens, files
//! outside the project (`..`, encoded `..`, absolute paths, symlinks),
//! state-changing requests without the session token or from a foreign
//! Origin, a bad value that must save nothing, and shell metacharacters
//! that must never reach a shell.
//!
//! Requests are written by hand over a `TcpStream` so that nothing
//! normalises a path before the server sees it, as a hostile page or tool
//! would send it.

use std::fs;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

fn examples() -> PathBuf {
    testkit::workspace_root().join("examples")
}

/// A running `xeagle2rad serve`, killed when dropped.
struct Served {
    child: Child,
    addr: SocketAddr,
    url: String,
    stderr: Option<ChildStderr>,
}

impl Served {
    fn start(dir: &Path, extra: &[&str]) -> Served {
        let mut child = Command::new(env!("CARGO_BIN_EXE_xeagle2rad"))
            .arg("serve")
            .args(extra)
            .arg(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("xeagle2rad serve starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line.trim().to_string();
        let hostport = url
            .strip_prefix("http://")
            .and_then(|u| u.strip_suffix('/'))
            .unwrap_or_else(|| panic!("serve printed '{url}', not http://HOST:PORT/"));
        let mut addr: SocketAddr = hostport.parse().unwrap();
        // A server on every interface is reached here through loopback.
        if addr.ip().is_unspecified() {
            addr.set_ip([127, 0, 0, 1].into());
        }
        let stderr = child.stderr.take();
        Served {
            child,
            addr,
            url,
            stderr,
        }
    }

    fn origin(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// The session token, read from the page as a browser would.
    fn token(&self) -> String {
        let r = http(self.addr, "GET", "/", &[], b"");
        assert_eq!(r.status, 200);
        let page = String::from_utf8_lossy(&r.body).into_owned();
        let at = page
            .find("name=\"xeagle2rad-token\" content=\"")
            .expect("the page carries the token");
        let rest = &page[at + "name=\"xeagle2rad-token\" content=\"".len()..];
        rest[..rest.find('"').unwrap()].to_string()
    }

    /// A request as the page makes it: token and our own Origin.
    fn post(&self, path: &str, body: &Value) -> Reply {
        let token = self.token();
        let origin = self.origin();
        http(
            self.addr,
            "POST",
            path,
            &[
                ("x-xeagle2rad-token", &token),
                ("Origin", &origin),
                ("Content-Type", "application/json"),
            ],
            body.to_string().as_bytes(),
        )
    }

    /// Stops the server and returns what it wrote on standard error.
    fn stop(mut self) -> String {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let mut s = String::new();
        if let Some(mut e) = self.stderr.take() {
            let _ = e.read_to_string(&mut s);
        }
        s
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

struct Reply {
    status: u16,
    body: Vec<u8>,
}

impl Reply {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| {
            panic!(
                "status {}: not JSON ({e}): {}",
                self.status,
                String::from_utf8_lossy(&self.body)
            )
        })
    }
}

/// One HTTP/1.1 request, the path sent exactly as given.
fn http(
    addr: SocketAddr,
    method: &str,
    path: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> Reply {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    let mut req = format!("{method} {path} HTTP/1.1\r\n");
    if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("host")) {
        req.push_str(&format!("Host: {addr}\r\n"));
    }
    req.push_str("Connection: close\r\n");
    for (k, v) in headers {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    req.push_str(&format!("Content-Length: {}\r\n\r\n", body.len()));
    s.write_all(req.as_bytes()).unwrap();
    s.write_all(body).unwrap();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).unwrap();
    let head_end = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("an HTTP reply");
    let head = String::from_utf8_lossy(&raw[..head_end]).into_owned();
    let status: u16 = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    let mut body = raw[head_end + 4..].to_vec();
    if head
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        body = unchunk(&body);
    }
    Reply { status, body }
}

fn unchunk(mut b: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let Some(eol) = b.windows(2).position(|w| w == b"\r\n") else {
            return out;
        };
        let size = usize::from_str_radix(String::from_utf8_lossy(&b[..eol]).trim(), 16).unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&b[eol + 2..eol + 2 + size]);
        b = &b[eol + 2 + size + 2..];
    }
}

/// The server's events of the current job until it ends (done, error or
/// cancelled), bounded in time.
fn job_end(addr: SocketAddr, within: Duration) -> Value {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    write!(
        s,
        "GET /api/events HTTP/1.1\r\nHost: {addr}\r\nAccept: text/event-stream\r\n\r\n"
    )
    .unwrap();
    let start = Instant::now();
    let mut r = BufReader::new(s);
    let mut line = String::new();
    while start.elapsed() < within {
        line.clear();
        match r.read_line(&mut line) {
            Ok(0) => break,
            Ok(_) => {}
            Err(e)
                if e.kind() == std::io::ErrorKind::WouldBlock
                    || e.kind() == std::io::ErrorKind::TimedOut =>
            {
                continue
            }
            Err(e) => panic!("events: {e}"),
        }
        if let Some(d) = line.trim_end().strip_prefix("data: ") {
            if let Ok(v) = serde_json::from_str::<Value>(d) {
                if matches!(v["kind"].as_str(), Some("done" | "error" | "cancelled")) {
                    return v;
                }
            }
        }
    }
    panic!("the job did not end within {within:?}")
}

/// A test-room project (model and materials, no options file yet) in
/// `root/project`, so `root` itself is outside the project.
fn project(root: &Path) -> PathBuf {
    let dir = root.join("project");
    fs::create_dir(&dir).unwrap();
    fs::copy(
        examples().join("testroom/testroom.asc"),
        dir.join("testroom.asc"),
    )
    .unwrap();
    fs::copy(examples().join("materials.rad"), dir.join("materials.rad")).unwrap();
    dir
}

/// The page's form for the test room: fixed date, light report.
fn testroom_form(s: &Served) -> Value {
    let r = http(s.addr, "GET", "/api/defaults", &[], b"");
    assert_eq!(r.status, 200);
    let mut f = r.json()["form"].clone();
    f["files"]["model"] = json!("testroom.asc");
    f["files"]["materials"] = json!(["materials.rad"]);
    f["daylight"]["use_today"] = json!(false);
    f["daylight"]["month"] = json!(6);
    f["daylight"]["day"] = json!(4);
    f["daylight"]["hour"] = json!(11);
    f["report"]["spacing"] = json!(1);
    f["report"]["bounces"] = json!(1);
    f["detail"]["quality"] = json!("low");
    f
}

#[test]
fn binds_loopback_on_a_free_port_by_default() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    let a = Served::start(&dir, &[]);
    let b = Served::start(&dir, &[]);
    assert!(a.url.starts_with("http://127.0.0.1:"), "{}", a.url);
    assert_ne!(a.addr.port(), 0);
    assert_ne!(
        a.addr.port(),
        b.addr.port(),
        "each server takes a free port"
    );
    assert_eq!(http(a.addr, "GET", "/", &[], b"").status, 200);
    let err = a.stop();
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn listening_beyond_loopback_warns() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    let s = Served::start(&dir, &["--listen", "0.0.0.0:0"]);
    assert!(s.url.starts_with("http://0.0.0.0:"), "{}", s.url);
    let err = s.stop();
    assert!(
        err.contains("xeagle2rad: warning: listening on 0.0.0.0:") && err.contains("not loopback"),
        "{err}"
    );
}

#[test]
fn no_file_outside_the_project_is_served() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    let secret = "SECRET-outside-the-project-7d1f";
    fs::write(tmp.path().join("x"), secret).unwrap();
    let outside = tmp.path().join("outside");
    fs::create_dir(&outside).unwrap();
    fs::write(outside.join("secret.txt"), secret).unwrap();
    fs::write(dir.join("inside.txt"), "inside").unwrap();
    std::os::unix::fs::symlink(outside.join("secret.txt"), dir.join("link.txt")).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("linkdir")).unwrap();
    let s = Served::start(&dir, &[]);

    // The control: a file inside is served, so a 404 below means refused.
    let ok = http(s.addr, "GET", "/files/inside.txt", &[], b"");
    assert_eq!(ok.status, 200);
    assert_eq!(ok.body, b"inside");

    let abs = outside.join("secret.txt").display().to_string();
    let abs_enc = abs.replace('/', "%2f");
    let attacks = [
        "/files/../x".to_string(),
        "/files/%2e%2e/x".to_string(),
        "/files/%2E%2E/x".to_string(),
        "/files/..%2fx".to_string(),
        "/files/%2e%2e%2fx".to_string(),
        "/files/./../x".to_string(),
        "/files/inside/../../x".to_string(),
        "/files/..\\x".to_string(),
        format!("/files/{abs}"),
        format!("/files/{abs_enc}"),
        format!("/files/%2f{}", &abs_enc[3..]),
        "/files/link.txt".to_string(),
        "/files/linkdir/secret.txt".to_string(),
        "/files/linkdir%2fsecret.txt".to_string(),
    ];
    for a in &attacks {
        let r = http(s.addr, "GET", a, &[], b"");
        let body = String::from_utf8_lossy(&r.body);
        assert!(!body.contains(secret), "{a} leaked the outside file");
        // The router may refuse a malformed path before the handler does
        // (400); anything served is a failure.
        assert!(
            r.status == 404 || r.status == 400,
            "{a}: status {} {body}",
            r.status
        );
        assert_eq!(r.status, 404, "{a}: {body}");
    }
}

#[test]
fn changes_need_the_token_and_our_own_origin() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    let s = Served::start(&dir, &[]);
    let token = s.token();
    assert_eq!(token.len(), 32, "a 128-bit token in hex: {token}");
    let other = Served::start(&dir, &[]);
    assert_ne!(other.token(), token, "each session has its own token");
    drop(other);
    let origin = s.origin();
    let form = testroom_form(&s);
    let opts = dir.join("xeagle2rad.toml");

    let cases: [(&str, Value, u16); 5] = [
        ("/api/validate", form.clone(), 200),
        ("/api/sky", form.clone(), 200),
        ("/api/save", form.clone(), 200),
        ("/api/cancel", json!({}), 200),
        ("/api/run", json!({"mode": "convert"}), 200),
    ];
    let mut on_disk: Option<Vec<u8>> = None;
    for (path, body, allowed) in &cases {
        let body = body.to_string();
        let b = body.as_bytes();
        let json = ("Content-Type", "application/json");
        let refused: [(&str, Vec<(&str, &str)>); 6] = [
            ("no token", vec![json, ("Origin", &origin)]),
            (
                "a wrong token",
                vec![
                    json,
                    ("x-xeagle2rad-token", "0123456789abcdef0123456789abcdef"),
                    ("Origin", &origin),
                ],
            ),
            ("no Origin", vec![json, ("x-xeagle2rad-token", &token)]),
            (
                "a foreign Origin",
                vec![
                    json,
                    ("x-xeagle2rad-token", &token),
                    ("Origin", "http://evil.example"),
                ],
            ),
            (
                "Origin null (a sandboxed or file: page)",
                vec![json, ("x-xeagle2rad-token", &token), ("Origin", "null")],
            ),
            (
                "a look-alike Origin",
                vec![
                    json,
                    ("x-xeagle2rad-token", &token),
                    ("Origin", "http://127.0.0.1.evil.example"),
                ],
            ),
        ];
        for (why, headers) in &refused {
            let r = http(s.addr, "POST", path, headers, b);
            assert_eq!(r.status, 403, "{path} with {why}");
            assert_eq!(
                fs::read(&opts).ok(),
                on_disk,
                "{path} with {why} changed the options file"
            );
        }
        let r = http(
            s.addr,
            "POST",
            path,
            &[json, ("x-xeagle2rad-token", &token), ("Origin", &origin)],
            b,
        );
        assert_eq!(
            r.status,
            *allowed,
            "{path}: {}",
            String::from_utf8_lossy(&r.body)
        );
        if *path == "/api/sky" {
            assert_eq!(
                &r.body[..8],
                b"\x89PNG\r\n\x1a\n",
                "the sky preview is a PNG"
            );
        }
        if *path == "/api/save" {
            assert!(
                opts.exists(),
                "a save with token and Origin writes the file"
            );
        }
        on_disk = fs::read(&opts).ok();
    }
    // The run that was allowed converts the model.
    let end = job_end(s.addr, Duration::from_secs(90));
    assert_eq!(end["kind"], "done", "{end}");
    // localhost is the same server as 127.0.0.1.
    let port = s.addr.port();
    let r = http(
        s.addr,
        "POST",
        "/api/validate",
        &[
            ("Content-Type", "application/json"),
            ("x-xeagle2rad-token", &token),
            ("Origin", &format!("http://localhost:{port}")),
        ],
        form.to_string().as_bytes(),
    );
    assert_eq!(r.status, 200);
}

#[test]
fn a_bad_value_is_refused_with_the_files_error_and_saves_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    let s = Served::start(&dir, &[]);
    let mut form = testroom_form(&s);
    assert_eq!(s.post("/api/save", &form).status, 200);
    let opts = dir.join("xeagle2rad.toml");
    let before = fs::read(&opts).unwrap();

    form["daylight"]["latitude"] = json!(95);
    let expected =
        "daylight.latitude: 95 is out of range, allowed -90 to 90 degrees, south negative";
    for path in ["/api/validate", "/api/save", "/api/sky"] {
        let r = s.post(path, &form);
        assert_eq!(r.status, 422, "{path}");
        let v = r.json();
        assert_eq!(v["field"], "daylight.latitude", "{path}: {v}");
        assert_eq!(v["error"], expected, "{path}: {v}");
    }
    assert_eq!(fs::read(&opts).unwrap(), before, "the options file changed");

    // A value of the wrong type, and a field the file does not know.
    form["daylight"]["latitude"] = json!("north");
    let v = s.post("/api/save", &form).json();
    assert_eq!(
        v["error"],
        "daylight.latitude: expected a number, found a string"
    );
    form["daylight"]["latitude"] = json!(-31.95);
    form["daylight"]["colour"] = json!(1);
    let r = s.post("/api/save", &form);
    assert_eq!(r.status, 422, "{}", String::from_utf8_lossy(&r.body));
    assert_eq!(fs::read(&opts).unwrap(), before, "the options file changed");
    // Not even shaped like the form: 400, and nothing written.
    let r = s.post("/api/save", &json!({"image": 3}));
    assert_eq!(r.status, 400);
    let r = http(
        s.addr,
        "POST",
        "/api/save",
        &[("x-xeagle2rad-token", &s.token()), ("Origin", &s.origin())],
        b"[image]\nxres = 1",
    );
    assert_eq!(r.status, 400);
    assert_eq!(fs::read(&opts).unwrap(), before, "the options file changed");
}

#[test]
fn shell_metacharacters_reach_no_shell() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    let s = Served::start(&dir, &[]);
    let pwned: Vec<PathBuf> = (0..4)
        .map(|i| tmp.path().join(format!("pwned{i}")))
        .collect();
    let mut form = testroom_form(&s);
    form["misc"]["radiance_options"] = json!(format!(
        "; touch {} && touch {} | touch {} $(touch {})",
        pwned[0].display(),
        pwned[1].display(),
        pwned[2].display(),
        pwned[3].display()
    ));
    form["misc"]["conversion_options"] = json!(format!("`touch {}`", pwned[0].display()));
    // A project name becomes file names: one that is no file stem is
    // refused before anything is written.
    let mut named = form.clone();
    named["files"]["name"] = json!("room; touch pwned-name");
    let r = s.post("/api/save", &named);
    assert_eq!(r.status, 422);
    assert_eq!(r.json()["field"], "files.name");
    let r = s.post("/api/save", &form);
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let r = s.post("/api/run", &json!({"mode": "both"}));
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let end = job_end(s.addr, Duration::from_secs(90));
    assert_eq!(end["kind"], "error", "{end}");
    // The conversion options are read first, by the geometry step.
    assert_eq!(
        end["text"].as_str().unwrap_or(""),
        "geometry: misc.conversion_options: unknown option '`touch', expected --prefix, --units, --up, --torus-step or --torus-tolerance",
        "{end}"
    );
    // Without them, the renderer's options are refused in their turn.
    form["misc"]["conversion_options"] = json!("");
    let r = s.post("/api/save", &form);
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let r = s.post("/api/run", &json!({"mode": "both"}));
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let end = job_end(s.addr, Duration::from_secs(90));
    assert_eq!(end["kind"], "error", "{end}");
    assert_eq!(
        end["text"].as_str().unwrap_or(""),
        "render: misc.radiance_options: unknown option ';'",
        "{end}"
    );
    for p in &pwned {
        assert!(!p.exists(), "{} was created: a shell ran", p.display());
    }
    assert!(!dir.join("pwned-name").exists());
    // A mode that is no mode is refused before anything runs.
    let r = s.post("/api/run", &json!({"mode": "both; touch x"}));
    assert_eq!(r.status, 400);
}

/// DNS rebinding: a page at http://evil.example:PORT whose name is made to
/// resolve to 127.0.0.1 is, to the browser, same-origin with itself, so it
/// may read every reply. The server must answer only requests addressed
/// to itself by Host (127.0.0.1:PORT or localhost:PORT), reads included.
#[test]
fn requests_for_a_foreign_host_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    fs::write(dir.join("inside.txt"), "inside").unwrap();
    let s = Served::start(&dir, &[]);
    let port = s.addr.port();
    for ok in [format!("127.0.0.1:{port}"), format!("localhost:{port}")] {
        let r = http(s.addr, "GET", "/files/inside.txt", &[("Host", &ok)], b"");
        assert_eq!(r.status, 200, "Host {ok}");
    }
    let evil = format!("evil.example:{port}");
    for path in [
        "/",
        "/files/inside.txt",
        "/api/options",
        "/api/defaults",
        "/api/report",
    ] {
        let r = http(s.addr, "GET", path, &[("Host", &evil)], b"");
        let body = String::from_utf8_lossy(&r.body);
        assert!(
            r.status == 421 || r.status == 403,
            "GET {path} with Host {evil}: status {} {body}",
            r.status
        );
        assert!(
            !body.contains("inside") && !body.contains("xeagle2rad-token"),
            "{path}: {body}"
        );
    }
}

#[test]
fn the_exposure_slider_tone_maps_only_the_projects_pictures() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = project(tmp.path());
    // A 2 x 1 picture written by our own writer, and one outside.
    let img = radimage::Image {
        width: 2,
        height: 1,
        pixels: vec![[0.5, 0.5, 0.5], [2.0, 2.0, 2.0]],
    };
    let mut hdr = Vec::new();
    radimage::hdr::write(
        &mut hdr,
        &img,
        &radimage::Header::default(),
        radimage::hdr::Encoding::Flat,
    )
    .unwrap();
    fs::write(dir.join("room_v1.hdr"), &hdr).unwrap();
    fs::write(tmp.path().join("outside.hdr"), &hdr).unwrap();
    let s = Served::start(&dir, &[]);
    let png = |q: &str| http(s.addr, "GET", &format!("/api/picture?{q}"), &[], b"");
    let a = png("file=room_v1.hdr&stops=0");
    assert_eq!(a.status, 200);
    assert!(a.body.starts_with(b"\x89PNG"), "not a PNG");
    let b = png("file=room_v1.hdr&stops=2");
    assert_eq!(b.status, 200);
    assert_ne!(a.body, b.body, "two stops brighter is another picture");
    for bad in [
        "file=..%2Foutside.hdr",
        "file=%2Ftmp%2Foutside.hdr",
        "file=xeagle2rad.toml",
        "file=room_v1.hdr&stops=nan",
        "stops=1",
    ] {
        let r = png(bad);
        assert!(r.status == 404 || r.status == 400, "{bad}: {}", r.status);
        assert!(
            !r.body.starts_with(b"\x89PNG"),
            "{bad}: a picture was served"
        );
    }
}
