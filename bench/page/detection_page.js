// The detection page's viewer (bench/detection_page.h): reads the embedded #vgrasp-data, builds
// one three.js object per layer and per candidate stage, a panel with the legend, switches, the
// outcome and eq. 2's terms, and writes what it built into #report (read by the page test).
(function () {
  'use strict';
  var t0 = performance.now();
  var report = { ready: false, webgl: false, points: {}, totals: {}, poses: {}, errors: [],
                 warnings: [] };
  function b64(s) {
    var bin = atob(s), n = bin.length, u = new Uint8Array(n);
    for (var i = 0; i < n; ++i) u[i] = bin.charCodeAt(i);
    return u.buffer;
  }
  function el(tag, attrs, html) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (html !== undefined) e.innerHTML = html;
    return e;
  }
  function esc(s) {
    return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
  }
  function fmt(v, d) { return v === null || v === undefined ? '–' : Number(v).toFixed(d); }

  // Colours of the stages that remove a pose (legend order = the paper's steps).
  var FATE_COLOURS = {
    'collision': 0x6e6e6e, 'clearance': 0x9c9c9c, 'palm not visible': 0xe6194b,
    'palm too close': 0xf58231, 'finger not visible': 0xffe119, 'V_g': 0xb04fd0,
    'reach': 0x4f7cff, 'classifier': 0x42d4f4, 'not scored': 0xbfef45,
    'not chosen': 0x3cb44b, 'chosen': 0xffffff, 'reached step VI': 0x3cb44b };
  var FATE_HIDDEN = { 'collision': true, 'clearance': true };
  // Table 1's types grouped as Fig. 8 colours them: surface, edges, spines, corners, tips, noise.
  function typeColour(t) {
    if (t === 0) return [0.75, 0.75, 0.75];
    var bits = 0;
    for (var b = t; b; b >>= 1) bits += b & 1;
    if (t === 15) return [1.0, 0.1, 0.1];
    if (bits === 1) return [0.2, 0.6, 1.0];
    if (bits === 3) return [1.0, 0.5, 0.0];
    if (t === 3 || t === 12) return [0.3, 0.9, 0.3];
    return [0.9, 0.3, 0.9];
  }
  function heightColour(u) {  // blue → cyan → yellow → red over the field's height
    u = Math.max(0, Math.min(1, u));
    var c = new THREE.Color();
    c.setHSL(0.66 * (1 - u), 0.9, 0.5);
    return [c.r, c.g, c.b];
  }

  try {
    var D = JSON.parse(document.getElementById('vgrasp-data').textContent);
    var ws = D.ws, wsMin = new THREE.Vector3(ws[0], ws[1], ws[2]);
    var wsSize = new THREE.Vector3(ws[3] - ws[0], ws[4] - ws[1], ws[5] - ws[2]);
    var view = document.getElementById('view');
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    report.webgl = !!renderer.getContext();
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(view.clientWidth, view.clientHeight);
    renderer.setClearColor(0x1d1f21);
    view.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    var camera = new THREE.PerspectiveCamera(45, view.clientWidth / view.clientHeight, 0.005, 20);
    camera.up.set(0, 0, 1);
    var layers = {};

    function decodePoints(L) {
      var q = new Uint16Array(b64(L.xyz)), n = q.length / 3, pos = new Float32Array(q.length);
      for (var i = 0; i < n; ++i)
        for (var a = 0; a < 3; ++a)
          pos[3 * i + a] = wsMin.getComponent(a) + q[3 * i + a] / 65535 * wsSize.getComponent(a);
      return pos;
    }
    function pointsLayer(name, L, size, colourOf, opacity) {
      var pos = decodePoints(L), n = pos.length / 3, col = new Float32Array(pos.length);
      for (var i = 0; i < n; ++i) {
        var c = colourOf(i, pos);
        col[3 * i] = c[0]; col[3 * i + 1] = c[1]; col[3 * i + 2] = c[2];
      }
      var g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      g.setAttribute('color', new THREE.BufferAttribute(col, 3));
      var m = new THREE.PointsMaterial({ size: size, vertexColors: THREE.VertexColors,
                                         transparent: opacity < 1, opacity: opacity,
                                         depthWrite: opacity >= 1 });
      var obj = new THREE.Points(g, m);
      scene.add(obj);
      layers[name] = obj;
      report.points[name] = g.getAttribute('position').count;
      report.totals[name] = L.total;
      return obj;
    }
    var zTop = 0.15;
    function byHeight(i, pos) { return heightColour(pos[3 * i + 2] / zTop); }
    var cloudTypes = new Uint8Array(b64(D.layers.cloud.type || ''));
    var cloud = pointsLayer('cloud', D.layers.cloud, 0.0025, byHeight, 1);
    function recolourCloud(mode) {
      var pos = cloud.geometry.getAttribute('position').array;
      var col = cloud.geometry.getAttribute('color');
      for (var i = 0; i < col.count; ++i) {
        var c = mode === 'type' ? typeColour(cloudTypes[i]) : byHeight(i, pos);
        col.setXYZ(i, c[0], c[1], c[2]);
      }
      col.needsUpdate = true;
    }
    pointsLayer('mapped_cloud', D.layers.mapped_cloud, D.resolution, byHeight, 1).visible = false;
    pointsLayer('mapped_vcloud', D.layers.mapped_vcloud, D.resolution,
                function () { return [0.45, 0.75, 1.0]; }, 0.25).visible = false;
    pointsLayer('unknown', D.layers.unknown, D.resolution,
                function () { return [0.75, 0.15, 0.15]; }, 0.35);

    // The camera frusta, out to the workspace's centre and a little beyond.
    var centre = new THREE.Vector3().addVectors(wsMin, wsSize.clone().multiplyScalar(0.5));
    var fr = [];
    D.cameras.forEach(function (c) {
      var T = new THREE.Matrix4().fromArray(c.T), o = new THREE.Vector3().setFromMatrixPosition(T);
      var d = 1.15 * o.distanceTo(centre), K = c.K, corners = [];
      [[0, 0], [K[0], 0], [K[0], K[1]], [0, K[1]]].forEach(function (uv) {
        corners.push(new THREE.Vector3((uv[0] - K[4]) / K[2] * d, (uv[1] - K[5]) / K[3] * d, d)
                       .applyMatrix4(T));
      });
      for (var k = 0; k < 4; ++k) {
        fr.push(o, corners[k], corners[k], corners[(k + 1) % 4]);
      }
    });
    var frg = new THREE.BufferGeometry().setFromPoints(fr);
    layers.frusta = new THREE.LineSegments(frg, new THREE.LineBasicMaterial({ color: 0xdddd55 }));
    scene.add(layers.frusta);
    report.points.frusta = D.cameras.length;

    // The field's outline (the workspace box) for orientation.
    var box = new THREE.Box3(wsMin, wsMin.clone().add(wsSize));
    var outline = new THREE.Box3Helper(box, 0x444444);
    scene.add(outline);

    // All N poses as line glyphs (wrist stub, palm bar, two fingers), one object per stage.
    var G = D.gripper, P = D.poses;
    var hands = new Float32Array(b64(P.hand)), fate = new Uint8Array(b64(P.fate));
    var perFate = {};
    for (var i = 0; i < P.n; ++i) {
      var f = D.fates[fate[i]];
      (perFate[f] = perFate[f] || []).push(i);
    }
    var fateObjs = {};
    D.fates.forEach(function (f) {
      var idx = perFate[f] || [], pos = new Float32Array(idx.length * 8 * 3), w = 0;
      idx.forEach(function (i) {
        var h = hands.subarray(9 * i, 9 * i + 9);
        var o = new THREE.Vector3(h[0], h[1], h[2]), a = new THREE.Vector3(h[3], h[4], h[5]);
        var c = new THREE.Vector3(h[6], h[7], h[8]);
        var half = G.aperture / 2 + G.finger_width / 2;
        var l = o.clone().addScaledVector(c, -half), r = o.clone().addScaledVector(c, half);
        var pts = [o.clone().addScaledVector(a, -0.02), o, l, r,
                   l, l.clone().addScaledVector(a, G.depth), r, r.clone().addScaledVector(a, G.depth)];
        pts.forEach(function (p) { pos[w++] = p.x; pos[w++] = p.y; pos[w++] = p.z; });
      });
      var g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      var obj = new THREE.LineSegments(g, new THREE.LineBasicMaterial({
        color: FATE_COLOURS[f] !== undefined ? FATE_COLOURS[f] : 0xff00ff,
        transparent: true, opacity: f === 'chosen' ? 1 : 0.55 }));
      obj.visible = !FATE_HIDDEN[f];
      scene.add(obj);
      fateObjs[f] = obj;
      report.poses[f] = g.getAttribute('position').count / 8;
    });

    // One pose's numbers, for a click on its glyph or #pose=K in the address.
    var scores = new Float32Array(b64(P.score)), vis = new Float32Array(b64(P.visibility));
    var widths = new Float32Array(b64(P.width));
    function poseInfo(i) {
      var num = function (v, d) { return isNaN(v) ? null : Number(v.toFixed(d)); };
      return { index: i, stage: D.fates[fate[i]], score: num(scores[i], 4),
               visibility: num(vis[i], 4), width: num(widths[i], 4),
               sample: Math.floor(i / P.orientations), orientation: i % P.orientations };
    }
    for (var k = 0; k < P.n; ++k)
      if (D.fates[fate[k]] === 'chosen') report.chosen_pose = poseInfo(k);

    // The chosen grasp as the KG-2's shape: two fingers (palm face to tips), the palm plate and
    // the wrist cylinder behind it, coloured by the attempt's outcome.
    var rec = D.record, outcomeClass = 'none', outcomeText = 'no attempt';
    if (rec && rec.event === 'attempt') {
      outcomeClass = rec.success ? 'success' : 'failure';
      outcomeText = rec.success ? 'success: the object is in the box'
                                : 'failed' + (rec.outcome ? ': ' + rec.outcome : '');
    } else if (rec && rec.event) {
      outcomeText = rec.event + (rec.lost_at ? ' (lost at ' + rec.lost_at + ')' : '') +
                    (rec.outcome ? ': ' + rec.outcome : '');
    } else if (!rec) {
      outcomeText = 'perception only (no attempt)';
    }
    if (D.chosen) {
      var h = D.chosen.hand;
      var ax = new THREE.Vector3(h[3], h[4], h[5]), cy = new THREE.Vector3(h[6], h[7], h[8]);
      var az = new THREE.Vector3().crossVectors(ax, cy);
      var hand = new THREE.Group();
      hand.matrixAutoUpdate = false;
      hand.matrix.makeBasis(ax, cy, az).setPosition(new THREE.Vector3(h[0], h[1], h[2]));
      var colour = outcomeClass === 'success' ? 0x55dd77 : outcomeClass === 'failure' ? 0xff5555
                                                                                      : 0xeeeeee;
      var mat = new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.6 });
      var palm = G.depth - G.palm_to_tip, flen = G.depth - palm;
      var outer = G.aperture + 2 * G.finger_width;
      [-1, 1].forEach(function (s) {
        var m = new THREE.Mesh(new THREE.BoxBufferGeometry(flen, G.finger_width, G.height), mat);
        m.position.set(palm + flen / 2, s * (G.aperture / 2 + G.finger_width / 2), 0);
        hand.add(m);
      });
      var plate = new THREE.Mesh(new THREE.BoxBufferGeometry(0.01, outer, 0.04), mat);
      plate.position.set(palm - 0.005, 0, 0);
      hand.add(plate);
      var wrist = new THREE.Mesh(
        new THREE.CylinderBufferGeometry(G.wrist_radius, G.wrist_radius, G.wrist_length, 24), mat);
      wrist.rotation.z = Math.PI / 2;
      wrist.position.set(palm - 0.01 - G.wrist_length / 2, 0, 0);
      hand.add(wrist);
      hand.add(new THREE.LineSegments(new THREE.EdgesGeometry(
        new THREE.BoxBufferGeometry(G.depth, D.chosen.width, G.height).translate(G.depth / 2, 0, 0)),
        new THREE.LineBasicMaterial({ color: 0xffffff })));
      scene.add(hand);
      layers.gripper = hand;
      report.chosen = true;
    } else {
      report.chosen = false;
    }

    // The panel: title, outcome, eq. 2, layers, stages.
    var panel = document.getElementById('panel');
    panel.appendChild(el('h1', {}, esc(D.title)));
    panel.appendChild(el('div', { 'class': 'outcome ' + outcomeClass }, esc(outcomeText)));
    if (rec && rec.detail) panel.appendChild(el('div', { 'class': 'note' }, esc(rec.detail)));
    if (D.chosen) {
      var T = D.chosen.terms, W = D.chosen.weights;
      var rows = '<tr><td></td><td class="n">term</td><td class="n">weight</td></tr>';
      [['visibility', 'a1 V_g (eq. 1)'], ['classifier', 'a2 classifier score'],
       ['manipulability', 'a3 manipulability'], ['arm_config', 'a4 arm similarity']]
        .forEach(function (k) {
          rows += '<tr><td>' + k[1] + '</td><td class="n">' + fmt(T[k[0]], 3) +
                  '</td><td class="n">' + fmt(W[k[0]], 2) + '</td></tr>';
        });
      panel.appendChild(el('h2', {}, 'chosen grasp' + (D.detector === 'vcloud' ? ': eq. 2' : '')));
      panel.appendChild(el('table', {}, rows + '<tr><td>E (value)</td><td class="n">' +
                                            fmt(D.chosen.value, 3) + '</td><td></td></tr>' +
                                            '<tr><td>width</td><td class="n">' +
                                            fmt(1000 * D.chosen.width, 1) + ' mm</td><td></td></tr>'));
      panel.appendChild(el('div', { 'class': 'note' },
                           'Terms as the detector ranked them (eq. 2 normalises each over the ' +
                           'candidates before weighting).'));
    }
    function toggle(obj, label, colour, count, total) {
      var row = el('tr');
      var id = 'cb' + Math.random().toString(36).slice(2);
      var cb = el('input', { type: 'checkbox', id: id });
      cb.checked = obj.visible;
      cb.addEventListener('change', function () { obj.visible = cb.checked; render(); });
      var td = el('td');
      td.appendChild(cb);
      td.appendChild(el('label', { 'for': id },
                        '<span class="swatch" style="background:#' +
                        ('00000' + colour.toString(16)).slice(-6) + '"></span>' + esc(label)));
      row.appendChild(td);
      row.appendChild(el('td', { 'class': 'n' }, String(count) +
                                                 (total !== undefined && total !== count
                                                    ? ' of ' + total : '')));
      return row;
    }
    panel.appendChild(el('h2', {}, 'layers (points shown)'));
    var lt = el('table');
    lt.appendChild(toggle(cloud, 'step I cloud', 0x8888ff, report.points.cloud,
                          report.totals.cloud));
    lt.appendChild(toggle(layers.mapped_cloud, 'mapped cloud', 0xd9b373,
                          report.points.mapped_cloud, report.totals.mapped_cloud));
    lt.appendChild(toggle(layers.mapped_vcloud, 'mapped v-cloud', 0x73bfff,
                          report.points.mapped_vcloud, report.totals.mapped_vcloud));
    lt.appendChild(toggle(layers.unknown, 'unseen (boundary)', 0xbf2626,
                          report.points.unknown, report.totals.unknown));
    lt.appendChild(toggle(layers.frusta, 'camera frusta', 0xdddd55, D.cameras.length));
    panel.appendChild(lt);
    var sel = el('select');
    sel.innerHTML = '<option value="height">colour the cloud by height</option>' +
                    '<option value="type">colour the cloud by point type (Table 1)</option>';
    sel.addEventListener('change', function () { recolourCloud(sel.value); render(); });
    panel.appendChild(sel);
    panel.appendChild(el('h2', {}, 'N = ' + P.n + ' hand poses, by the stage that removed them'));
    var ft = el('table');
    D.fates.forEach(function (f) {
      if (!report.poses[f]) return;
      ft.appendChild(toggle(fateObjs[f], f, FATE_COLOURS[f], report.poses[f]));
    });
    panel.appendChild(ft);
    if (!D.filters_applied)
      panel.appendChild(el('div', { 'class': 'note' },
                           'The reference method: no v-cloud filters (step V) ran.'));
    if (rec && rec.event)
      panel.appendChild(el('div', { 'class': 'note' },
                           'round ' + rec.round + ', trial ' + rec.trial + ', detection ' +
                           rec.detection + '; ' + rec.objects_in_field + ' object(s) left'));
    var picked = el('div', { 'class': 'note', id: 'picked' }, 'Click a pose for its numbers.');
    panel.appendChild(el('h2', {}, 'pose'));
    panel.appendChild(picked);
    var marker = new THREE.LineSegments(new THREE.BufferGeometry(),
                                        new THREE.LineBasicMaterial({ color: 0xff00ff }));
    scene.add(marker);
    function pick(i) {
      var q = poseInfo(i);
      picked.innerHTML = 'pose ' + i + ' (sample ' + q.sample + ', orientation ' + q.orientation +
                         '): <b>' + esc(q.stage) + '</b><br>classifier score ' +
                         fmt(q.score, 3) + ', V_g ' + fmt(q.visibility, 3) + ', width ' +
                         (q.width ? fmt(1000 * q.width, 1) + ' mm' : '–');
      var src = fateObjs[q.stage].geometry.getAttribute('position');
      var j = perFate[q.stage].indexOf(i), pts = [];
      for (var v = 0; v < 8; ++v) pts.push(new THREE.Vector3().fromBufferAttribute(src, 8 * j + v));
      marker.geometry.dispose();
      marker.geometry = new THREE.BufferGeometry().setFromPoints(pts);
      report.picked = q;
      render();
    }
    var raycaster = new THREE.Raycaster(), down = null;
    raycaster.params.Line.threshold = 0.002;
    renderer.domElement.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
    renderer.domElement.addEventListener('pointerup', function (e) {
      if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
      var r = renderer.domElement.getBoundingClientRect();
      raycaster.setFromCamera(new THREE.Vector2((e.clientX - r.left) / r.width * 2 - 1,
                                                -(e.clientY - r.top) / r.height * 2 + 1), camera);
      var objs = D.fates.map(function (f) { return fateObjs[f]; })
                        .filter(function (o) { return o.visible; });
      var hit = raycaster.intersectObjects(objs)[0];
      if (!hit) return;
      var f = D.fates[D.fates.map(function (g) { return fateObjs[g]; }).indexOf(hit.object)];
      pick(perFate[f][Math.floor(hit.index / 8)]);
    });
    panel.appendChild(el('div', { 'class': 'note' },
                         'Drag to orbit, scroll to zoom, right-drag to pan. Collision poses are ' +
                         'drawn where the hand search started.'));

    // The view starts at the first camera, looking at the field.
    var target = centre.clone();
    target.z = 0.03;
    if (D.cameras.length) {  // from behind the first camera, so the whole field is in view
      camera.position.setFromMatrixPosition(new THREE.Matrix4().fromArray(D.cameras[0].T));
      camera.position.sub(target).multiplyScalar(1.25).add(target);
    } else {
      camera.position.set(0.6, 0.6, 0.6);
    }
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(target);
    camera.lookAt(target);
    controls.update();
    function render() { renderer.render(scene, camera); }
    controls.addEventListener('change', render);
    window.addEventListener('resize', function () {
      camera.aspect = view.clientWidth / view.clientHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(view.clientWidth, view.clientHeight);
      render();
    });
    render();
    var m = /pose=([0-9]+)/.exec(window.location.hash);
    if (m && +m[1] < P.n) pick(+m[1]);
    report.ready = true;
  } catch (e) {
    window.vgraspErrors.push('page: ' + (e && e.stack ? e.stack : e));
  }
  report.build_ms = performance.now() - t0;  // this script: decode, build, first frame
  report.load_ms = performance.now();  // since the navigation started: the page as a user waits
  report.errors = window.vgraspErrors;
  report.warnings = window.vgraspWarnings;
  document.getElementById('report').textContent = JSON.stringify(report);
})();
