// The sdlc report viewer: reads the scene the compiler wrote into the page
// (JSON in #sdlc-data, mesh arrays as base64 in #sdlc-blob-N), builds it with
// three.js (the global THREE, bundled with the page), renders on demand and
// exposes window.sdlcReport for tests: readiness, timings, screen positions.
(function () {
  'use strict';
  const t0 = performance.now();
  const BACKGROUND = '#f4f5f7';
  const MARKER_COLORS = { error: '#e03131', warning: '#ffb000', remark: '#ffffff', note: '#ffffff', choice: '#7048e8' };
  const api = { ready: false, errors: [], background: BACKGROUND, selected: -1 };
  window.sdlcReport = api;

  const data = JSON.parse(document.getElementById('sdlc-data').textContent);

  function decode(id) {
    const text = document.getElementById('sdlc-blob-' + id).textContent;
    if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text).buffer;
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return bytes.buffer;
  }

  // The inverse of the writer's delta_varints: zigzag LEB128 differences.
  function decodeIndices(bytes, count) {
    const out = new Uint32Array(count);
    let prev = 0, at = 0;
    for (let k = 0; k < count; k++) {
      let v = 0, shift = 0, b;
      do {
        b = bytes[at++];
        v |= (b & 127) << shift;
        shift += 7;
      } while (b & 128);
      prev = (prev + ((v >>> 1) ^ -(v & 1))) | 0;
      out[k] = prev;
    }
    return out;
  }

  function darker(hex, f) {
    const c = new THREE.Color(hex);
    return c.multiplyScalar(f);
  }

  // ------------------------------------------------------------ scene
  const canvas = document.getElementById('scene');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const R = data.radius;
  const camera = new THREE.PerspectiveCamera(35, 1, R / 50, R * 50);
  camera.up.set(0, 0, 1);
  scene.add(camera);
  scene.add(new THREE.AmbientLight(0xffffff, 1.1));
  const headlight = new THREE.DirectionalLight(0xffffff, 2.2);
  headlight.position.set(0.3, 0.5, 1);
  camera.add(headlight);

  const layers = {};
  for (const name of ['mesh', 'contours', 'markers', 'choices', 'links']) {
    layers[name] = new THREE.Group();
    scene.add(layers[name]);
  }

  function segments(positionAttr, index, color) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', positionAttr);
    g.setIndex(new THREE.BufferAttribute(index, 1));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color }));
  }

  function objectColor(object) {
    return object >= 0 ? data.objects[object].color : '#9aa0a6';
  }

  function buildUnit(unit, u) {
    const positions = new Float32Array(decode(unit.positions));
    const indices = decodeIndices(new Uint8Array(decode(unit.indices)), unit.indexCount);
    const position = new THREE.BufferAttribute(positions, 3);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', position);
    geometry.setIndex(new THREE.BufferAttribute(indices, 1));
    const materials = [];
    unit.groups.forEach((g, i) => {
      geometry.addGroup(g.start * 3, g.count * 3, i);
      materials.push(new THREE.MeshLambertMaterial({
        color: objectColor(g.object), flatShading: true, side: data.checks[u].closed ? THREE.FrontSide : THREE.DoubleSide,
        polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 2,
      }));
    });
    geometry.boundingSphere = new THREE.Sphere(new THREE.Vector3(0, 0, 0), R * 1.01);
    if (indices.length) layers.mesh.add(new THREE.Mesh(geometry, materials));

    contourBuilders.push(() => buildContours(unit, position));

    const bridgeIndex = [];
    for (const b of unit.bridges) bridgeIndex.push(b.a, b.b);
    const canyonIndex = [];
    for (const ring of unit.canyons)
      for (let i = 0; i < ring.length; i++) canyonIndex.push(ring[i], ring[(i + 1) % ring.length]);
    if (bridgeIndex.length) layers.choices.add(segments(position, new Uint32Array(bridgeIndex), '#7048e8'));
    if (canyonIndex.length) layers.choices.add(segments(position, new Uint32Array(canyonIndex), '#9c36b5'));
    if (unit.added.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', position);
      g.setIndex(new THREE.BufferAttribute(new Uint32Array(unit.added), 1));
      layers.choices.add(new THREE.Points(g, new THREE.PointsMaterial({ color: '#111111', size: 5, sizeAttenuation: false })));
    }
    if (unit.links.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(unit.links.flat()), 3));
      layers.links.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: '#495057' })));
    }
  }

  // Contours: closed polylines over the mesh's own vertices, one line set an
  // object; built when first shown (a large input starts with them hidden).
  const contourBuilders = [];
  function buildContours(unit, position) {
    const byObject = new Map();
    for (const [first, count, object] of unit.contours) {
      if (!byObject.has(object)) byObject.set(object, []);
      byObject.get(object).push([first, count]);
    }
    for (const [object, list] of byObject) {
      let n = 0;
      for (const [, count] of list) n += count;
      const index = new Uint32Array(2 * n);
      let k = 0;
      for (const [first, count] of list)
        for (let i = 0; i < count; i++) {
          index[k++] = first + i;
          index[k++] = first + (i + 1) % count;
        }
      layers.contours.add(segments(position, index, darker(objectColor(object), 0.1)));
    }
  }
  function showContours() {
    while (contourBuilders.length) contourBuilders.pop()();
  }

  const markerMeshes = [];  // index in data.markers -> sphere, or null when not located
  function buildMarkers() {
    const sphere = new THREE.SphereGeometry(R * 0.022, 16, 12);
    data.markers.forEach((m, i) => {
      if (!m.position) {
        markerMeshes.push(null);
        return;
      }
      const mesh = new THREE.Mesh(sphere, new THREE.MeshBasicMaterial({
        color: MARKER_COLORS[m.severity] || '#ffffff', depthTest: false, transparent: true, opacity: 0.95,
      }));
      mesh.position.fromArray(m.position);
      mesh.renderOrder = 10;
      mesh.userData.marker = i;
      (m.kind === 'choice' ? layers.choices : layers.markers).add(mesh);
      markerMeshes.push(mesh);
    });
  }

  // ------------------------------------------------------------ side panel
  function fmt(x) {
    if (x === undefined || x === null) return '—';
    if (typeof x !== 'number') return String(x);
    return Number.isInteger(x) ? String(x) : x.toPrecision(5);
  }

  function buildPanel() {
    document.getElementById('title').textContent = data.title;
    document.getElementById('command').textContent = data.command;
    const tbody = document.querySelector('#measurements tbody');
    const many = data.checks.length > 1;
    for (const o of data.objects) {
      const tr = document.createElement('tr');
      const cells = ['', many ? o.label + ': ' + o.name : o.name, o.sections, o.triangles, o.area, o.volume, o.genus, o.status];
      cells.forEach((c, i) => {
        const td = document.createElement('td');
        if (i === 0) {
          const s = document.createElement('span');
          s.className = 'swatch';
          s.style.background = o.color;
          td.appendChild(s);
        } else {
          td.textContent = fmt(c);
        }
        tr.appendChild(td);
      });
      tbody.appendChild(tr);
    }
    const checks = document.getElementById('checks');
    for (const c of data.checks) {
      const div = document.createElement('div');
      if (c.check === 'not run')
        div.textContent = `${c.label}: no mesh; the compile stopped with ${c.errors} error${c.errors === 1 ? '' : 's'}` +
          ' (the markers show where)';
      else
        div.textContent = `${c.label}: ${c.vertices} vertices, ${c.triangles} triangles, area ${fmt(c.area)}, ` +
          `volume ${fmt(c.volume)}, genus ${c.genus >= 0 ? c.genus : '—'}; mesh check ${c.check}` +
          (c.problems.length ? ': ' + c.problems.join('; ') : '');
      checks.appendChild(div);
    }
    const list = document.getElementById('diagnostics');
    data.markers.forEach((m, i) => {
      const li = document.createElement('li');
      const sev = document.createElement('span');
      sev.className = 'sev sev-' + m.severity;
      sev.textContent = m.severity + (m.position ? '' : ' (no location)');
      li.appendChild(sev);
      li.appendChild(document.createTextNode(' ' + m.text.split('\n')[0]));
      li.addEventListener('click', () => select(i));
      list.appendChild(li);
    });
  }

  function select(i) {
    const list = document.getElementById('diagnostics').children;
    if (api.selected >= 0) {
      list[api.selected].classList.remove('selected');
      if (markerMeshes[api.selected]) markerMeshes[api.selected].scale.setScalar(1);
    }
    api.selected = i;
    const message = document.getElementById('message');
    message.classList.remove('empty');
    message.textContent = data.markers[i].text;
    // A diagnostic keeps its columns (the caret under the source line); a choice wraps.
    message.style.whiteSpace = data.markers[i].kind === 'choice' ? 'pre-wrap' : 'pre';
    list[i].classList.add('selected');
    if (markerMeshes[i]) markerMeshes[i].scale.setScalar(1.7);
    render();
  }

  // ------------------------------------------------------------ interaction
  let controls;
  function render() {
    renderer.render(scene, camera);
  }

  // Each frame of a large mesh is costly in software: draw only when the size changed.
  let drawnSize = '';
  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (!w || !h || drawnSize === `${w}x${h}`) return;
    drawnSize = `${w}x${h}`;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }

  function pick(event) {
    const rect = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1,
                                  -((event.clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, camera);
    const shown = markerMeshes.filter((m) => m && m.parent.visible);
    const hit = ray.intersectObjects(shown, false)[0];
    if (hit) select(hit.object.userData.marker);
  }

  // Software rendering draws a line set as slowly as the mesh: on a large
  // input the contours start hidden (the checkbox shows them).
  const CONTOURS_SHOWN_UP_TO = 200000;

  function bindToggles() {
    let points = 0;
    for (const u of data.units) for (const c of u.contours) points += c[1];
    if (points > CONTOURS_SHOWN_UP_TO) document.getElementById('show-contours').checked = false;
    for (const name of Object.keys(layers)) {
      const box = document.getElementById('show-' + name);
      layers[name].visible = box.checked;
      if (name === 'contours' && box.checked) showContours();
      box.addEventListener('change', () => {
        if (name === 'contours' && box.checked) showContours();
        layers[name].visible = box.checked;
        render();
      });
    }
  }

  // Client coordinates of a world point (x, y) and whether it is in front of the camera.
  function toScreen(v) {
    const rect = canvas.getBoundingClientRect();
    const p = v.clone().project(camera);
    return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height, visible: p.z < 1 };
  }

  api.markerScreen = (i) => (markerMeshes[i] ? toScreen(markerMeshes[i].position) : null);
  // The screen rectangle that holds every mesh: the projected corners of its box.
  api.meshScreenBox = () => {
    const box = new THREE.Box3();
    layers.mesh.children.forEach((m) => { m.geometry.computeBoundingBox(); box.union(m.geometry.boundingBox); });
    if (box.isEmpty()) return null;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let k = 0; k < 8; k++) {
      const s = toScreen(new THREE.Vector3(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
                                           k & 4 ? box.max.z : box.min.z));
      x0 = Math.min(x0, s.x), y0 = Math.min(y0, s.y), x1 = Math.max(x1, s.x), y1 = Math.max(y1, s.y);
    }
    return { x0, y0, x1, y1 };
  };
  api.objects = data.objects.map((o) => ({ name: o.name, color: o.color }));
  api.markers = data.markers.map((m) => ({ severity: m.severity, code: m.code, located: !!m.position, text: m.text }));
  api.render = render;

  api.phases = {};
  function phase(name, f) {
    const t = performance.now();
    f();
    api.phases[name] = performance.now() - t;
  }

  function start() {
    api.phases.start = t0;
    phase('units', () => data.units.forEach(buildUnit));
    buildMarkers();
    buildPanel();
    bindToggles();
    controls = new THREE.OrbitControls(camera, canvas);
    controls.target.set(0, 0, 0);
    controls.enableDamping = false;
    let down = null;
    canvas.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
    canvas.addEventListener('pointerup', (e) => {
      if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 5) pick(e);
      down = null;
    });
    // From the front-right, above, far enough for the bounding sphere to fit.
    const aspect = canvas.clientWidth / Math.max(1, canvas.clientHeight);
    const tan = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
    const half = Math.atan(Math.min(tan, tan * aspect));
    camera.position.set(0.55, -0.75, 0.42).normalize().multiplyScalar(R / Math.sin(half));
    controls.update();
    controls.addEventListener('change', render);
    new ResizeObserver(resize).observe(canvas);
    phase('first frame', resize);
    // Wait for the GPU to finish the first frame before calling it drawn.
    const gl = renderer.getContext();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    api.buildMs = performance.now() - t0;
    api.firstFrameMs = performance.now();
    requestAnimationFrame(() => { api.ready = true; document.body.dataset.ready = '1'; });
  }

  try {
    start();
  } catch (e) {
    api.errors.push(String(e && e.stack || e));
    const message = document.getElementById('message');
    message.textContent = 'The viewer failed: ' + e;
    throw e;
  }
})();
