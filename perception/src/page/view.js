// view.html's script: builds the three.js scene from the inline data (graspga.view/1,
// docs/formats.md) and wires the panel. Geometry is in the input's frame C, metres; the
// first view is the pinhole K of data.view, exactly (the projection matrix is K's).
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('graspga-data').textContent);
  // What a test (or a user's script) can read: drawn once a frame is on the canvas.
  const state = (window.graspgaView = { drawn: false, item: -1, frames: 0, errors: [] });

  function decode(b64, Type) {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  const rgb = (c) => new THREE.Color(c[0] / 255, c[1] / 255, c[2] / 255);

  // --- three.js objects, each tagged with its layer --------------------------------------
  function makePoints(p) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(p.positions, Float32Array), 3));
    g.setAttribute('color', new THREE.BufferAttribute(decode(p.colors, Uint8Array), 3, true));
    const m = new THREE.PointsMaterial({ size: p.size_m, vertexColors: THREE.VertexColors, sizeAttenuation: true });
    return new THREE.Points(g, m);
  }
  function makeMesh(d) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(d.positions, Float32Array), 3));
    g.setIndex(new THREE.BufferAttribute(decode(d.indices, Uint32Array), 1));
    const withColours = d.colors !== undefined;
    if (withColours) g.setAttribute('color', new THREE.BufferAttribute(decode(d.colors, Uint8Array), 3, true));
    g.computeVertexNormals();
    const m = new THREE.MeshPhongMaterial({
      color: withColours ? 0xffffff : rgb(d.color),
      vertexColors: withColours ? THREE.VertexColors : THREE.NoColors,
      flatShading: d.flat,
      shininess: 25,
      side: THREE.DoubleSide,
      transparent: d.opacity < 1,
      opacity: d.opacity,
      depthWrite: d.opacity >= 1,
    });
    return new THREE.Mesh(g, m);
  }
  function makeLines(d) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(d.positions, Float32Array), 3));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: rgb(d.color) }));
  }

  const scene = new THREE.Scene();
  const all = []; // { object, layer, item } (item -1: always, else only while selected)
  function add(object, layer, item) {
    scene.add(object);
    all.push({ object, layer, item });
  }
  data.clouds.forEach((p) => add(makePoints(p), p.layer, -1));
  data.meshes.forEach((m) => add(makeMesh(m), m.layer, -1));
  data.lines.forEach((l) => add(makeLines(l), l.layer, -1));
  data.items.forEach((it, k) => {
    it.meshes.forEach((m) => add(makeMesh(m), m.layer, k));
    it.lines.forEach((l) => add(makeLines(l), l.layer, k));
  });

  // --- the camera: K's projection, placed at X_CV ------------------------------------------
  const v = data.view;
  const X_CV = new THREE.Matrix4().fromArray(v.X_CV);
  const eye = new THREE.Vector3().setFromMatrixPosition(X_CV);
  const zV = new THREE.Vector3().setFromMatrixColumn(X_CV, 2).normalize();
  const yV = new THREE.Vector3().setFromMatrixColumn(X_CV, 1).normalize();
  const target = new THREE.Vector3().fromArray(v.orbit_target_C);
  const depth = Math.max(0.05, target.clone().sub(eye).dot(zV));
  const near = 0.01, far = 50;
  const camera = new THREE.PerspectiveCamera(45, v.width / v.height, near, far);
  camera.up.copy(yV).negate(); // image up; OrbitControls reads it once, when it is made
  function setProjection() {
    // Optical frame (x right, y down, z forward) seen through three's camera (x right, y up,
    // looking down -z): the rows of K's projection in OpenGL's clip space.
    const w = v.width, h = v.height;
    camera.projectionMatrix.set(
      2 * v.fx / w, 0, 1 - 2 * v.cx / w, 0,
      0, 2 * v.fy / h, 2 * v.cy / h - 1, 0,
      0, 0, -(far + near) / (far - near), -2 * far * near / (far - near),
      0, 0, -1, 0);
    camera.projectionMatrixInverse.getInverse(camera.projectionMatrix);
  }
  function cameraView() {
    camera.position.copy(eye);
    controls.target.copy(eye).addScaledVector(zV, depth);
    controls.update();
  }
  scene.add(camera);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x707070, 0.75));
  const headlight = new THREE.DirectionalLight(0xffffff, 0.55);
  headlight.position.set(0.3, 0.6, 1);
  camera.add(headlight);

  const canvas = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setClearColor(0xffffff, 1);
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.screenSpacePanning = true;
  controls.enableKeys = false;
  setProjection();
  cameraView();

  // The canvas keeps K's aspect ratio, as large as the stage allows.
  function fit() {
    const stage = document.getElementById('stage');
    const s = Math.min(stage.clientWidth / v.width, stage.clientHeight / v.height);
    renderer.setSize(Math.max(1, Math.floor(v.width * s)), Math.max(1, Math.floor(v.height * s)));
    setProjection();
  }

  // --- the panel ---------------------------------------------------------------------------
  const layerOn = {};
  data.layers.forEach((l) => (layerOn[l.name] = l.visible));
  let selected = data.selected_item;

  function fillTable(el, rows) {
    el.innerHTML = '';
    rows.forEach(([k, val]) => {
      const tr = el.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = val;
    });
  }
  document.getElementById('title').textContent = data.title;
  data.notes.forEach((n) => {
    const d = document.createElement('div');
    d.className = 'note';
    d.textContent = n;
    document.getElementById('notes').appendChild(d);
  });
  fillTable(document.getElementById('facts'), data.facts);
  const layersEl = document.getElementById('layers');
  data.layers.forEach((l) => {
    const lab = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = l.visible;
    box.dataset.layer = l.name;
    box.addEventListener('change', () => {
      layerOn[l.name] = box.checked;
      draw();
    });
    lab.appendChild(box);
    lab.appendChild(document.createTextNode(' ' + l.name));
    layersEl.appendChild(lab);
  });
  document.getElementById('items-heading').textContent = data.items.length ? data.items_heading : '';
  const buttons = data.items.map((it, k) => {
    const b = document.createElement('button');
    b.textContent = it.label;
    b.dataset.index = k;
    b.addEventListener('click', () => select(k));
    document.getElementById('items').appendChild(b);
    return b;
  });
  document.getElementById('reset').addEventListener('click', () => {
    cameraView();
    draw();
  });

  function select(k) {
    selected = k;
    buttons.forEach((b, i) => b.classList.toggle('selected', i === k));
    fillTable(document.getElementById('item-facts'), k >= 0 ? data.items[k].facts : []);
    draw();
  }

  let pending = false;
  function draw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      all.forEach((e) => (e.object.visible = !!layerOn[e.layer] && (e.item < 0 || e.item === selected)));
      renderer.render(scene, camera);
      state.frames += 1;
      state.item = selected;
      state.drawn = true;
      document.title = data.title + ' [drawn' + (selected >= 0 ? ', ' + data.items_heading + ' ' + selected : '') + ']';
    });
  }
  controls.addEventListener('change', draw);
  window.addEventListener('resize', () => {
    fit();
    draw();
  });
  fit();
  select(selected);
})();
