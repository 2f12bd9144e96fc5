// The 3-D view of report.html (tetraj/html_report.py): the MeshCat viewer (bundled above this script, with
// three.js) shows the robot's bodies, posed at every frame by the link frames that the core computed.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("tetraj-scene").textContent);
  const THREE = MeshCat.THREE;
  const pane = document.getElementById("viewer");
  const V = new MeshCat.Viewer(pane);
  const paneSize = V.set_3d_pane_size.bind(V);
  V.set_3d_pane_size = (w, h) => paneSize(w, h === undefined ? pane.clientHeight : h);
  const state = { frame: 0, playing: true, ready: false, frames: D.anim.t.length, rendered: 0 };
  window.tetraj = state;
  // for tests and the console: the pose (column-major 4x4) of body b as shown, and the shape count
  state.pose = (b) => Array.from(V.scene_tree.find(["robot", "b" + b]).object.matrix.elements);
  state.meshes = () => D.shapes.filter((s) => s.kind === "mesh").length;

  function bytes(b64) {
    const s = atob(b64);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }
  async function gunzip(b64) {
    const stream = new Blob([bytes(b64)]).stream().pipeThrough(new DecompressionStream("gzip"));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }
  const poses = new Float32Array(bytes(D.anim.poses).buffer);
  const tool = new Float32Array(bytes(D.anim.tool).buffer);
  const nFrames = D.anim.link_frames.length;
  const material = () => new THREE.MeshLambertMaterial({ color: 0xb8bcc8 });

  function primitive(sh) {
    const d = sh.dims;
    const m = new THREE.Matrix4();
    let g;
    if (sh.kind === "box") g = new THREE.BoxGeometry(d.size[0], d.size[1], d.size[2]);
    else if (sh.kind === "sphere") g = new THREE.SphereGeometry(d.radius, 24, 16);
    else if (sh.kind === "cylinder" || sh.kind === "joint") {
      g = new THREE.CylinderGeometry(d.radius, d.radius, d.length, 24);
      g.rotateX(Math.PI / 2); // three.js cylinders lie along y, URDF's and the joints' along z
    } else if (sh.kind === "stick") {
      const to = new THREE.Vector3(...sh.to);
      g = new THREE.CylinderGeometry(d.radius, d.radius, to.length(), 16);
      g.translate(0, to.length() / 2, 0);
      m.makeRotationFromQuaternion(
        new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), to.clone().normalize()));
    }
    const mesh = new THREE.Mesh(g, sh.kind === "joint" ? new THREE.MeshLambertMaterial({ color: 0x3060c0 }) : material());
    if (sh.matrix) m.fromArray(sh.matrix);
    mesh.applyMatrix4(m);
    const group = new THREE.Group();
    group.add(mesh);
    return group;
  }

  async function addShape(sh, k) {
    const path = "/robot/b" + sh.body + "/s" + k;
    if (sh.kind !== "mesh") {
      V.set_object(path.split("/").filter((x) => x), primitive(sh));
      return;
    }
    const raw = await gunzip(sh.data);
    const data = sh.format === "stl" ? raw : new TextDecoder().decode(raw);
    const gid = "g" + k, mid = "m" + k;
    V.handle_command({
      type: "set_object", path: path,
      object: {
        metadata: { version: 4.5, type: "Object" },
        geometries: [{ uuid: gid, type: "_meshfile_geometry", format: sh.format, data: data }],
        materials: [{ uuid: mid, type: "MeshLambertMaterial", color: 0xb8bcc8 }],
        object: { uuid: "o" + k, type: "Mesh", geometry: gid, material: mid, matrix: sh.matrix },
      },
    });
  }

  function addPath() {
    const p = D.path.position, r = D.path.ratio;
    const g = new THREE.BufferGeometry();
    const colour = r.flatMap((v) => { const c = Math.min(Math.max(v, 0), 1); return [c, 0.15, 1 - c]; });
    g.setAttribute("position", new THREE.Float32BufferAttribute(p.flat(), 3));
    g.setAttribute("color", new THREE.Float32BufferAttribute(colour, 3));
    V.set_object(["path", "line"], new THREE.Line(g, new THREE.LineBasicMaterial({ vertexColors: true })));
    D.marks.forEach((mk, i) => {
      const s = new THREE.Mesh(new THREE.SphereGeometry(mk.binding ? 0.012 : 0.008, 16, 12),
        new THREE.MeshBasicMaterial({ color: mk.binding ? 0xff00ff : 0xff2020 }));
      s.position.set(...mk.position);
      V.set_object(["path", "mark" + i], s);
    });
    V.set_object(["tool"], new THREE.AxesHelper(D.tool_axes));
  }

  function show(f) {
    state.frame = f;
    for (let b = 0; b < D.bodies.length; b++) {
      const i = D.anim.link_frames.indexOf(D.bodies[b].frame);
      V.set_transform(["robot", "b" + b], Array.from(poses.subarray((f * nFrames + i) * 16, (f * nFrames + i + 1) * 16)));
    }
    V.set_transform(["tool"], Array.from(tool.subarray(f * 16, f * 16 + 16)));
    document.getElementById("slider").value = f;
    document.getElementById("clock").textContent =
      "t = " + D.anim.t[f].toFixed(3) + " s of " + D.anim.t[state.frames - 1].toFixed(3) + " s (frame " + f + ")";
    V.set_dirty();
  }

  function camera() {
    const c = D.view.centre, d = D.view.distance;
    V.controls.target.set(c[0], c[2], -c[1]); // the camera's parent frame is the world turned about x
    V.camera.position.set(c[0] + d, c[2] + 0.7 * d, -c[1] + d);
    V.controls.update();
  }

  async function start() {
    V.set_3d_pane_size();
    addPath();
    await Promise.all(D.shapes.map(addShape));
    camera();
    show(0);
    const button = document.getElementById("play");
    button.onclick = () => { state.playing = !state.playing; button.textContent = state.playing ? "pause" : "play"; last = null; };
    const slider = document.getElementById("slider");
    slider.max = state.frames - 1;
    slider.oninput = () => { state.playing = false; button.textContent = "play"; show(parseInt(slider.value)); };
    let last = null, acc = 0;
    function tick(now) {
      if (state.playing) {
        if (last !== null) acc += (now - last) / 1000;
        last = now;
        const f = Math.floor(acc * D.fps) % state.frames;
        if (f !== state.frame) show(f);
      } else last = null;
      state.rendered++;
      requestAnimationFrame(tick);
    }
    requestAnimationFrame(tick);
    state.ready = true;
  }
  start().catch((e) => console.error("report viewer: " + e));
})();
