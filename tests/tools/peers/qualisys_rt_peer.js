// A QTM RT receiver nobody here wrote: Qualisys' own npm package qualisys-rt (protocol 1.19),
// connected to usolver-replay --serve qtm. Prints the 3D labels, then one JSON line per frame
// ({"frame": N, "markers": [[x, y, z] | null, ...]}, mm), until the server says "no more data".
//   node qualisys_rt_peer.js NODE_MODULES PORT MAX_FRAMES
'use strict';
const [modules, port, maxFrames] = process.argv.slice(2);
const { Api } = require(require('path').join(modules, 'qualisys-rt'));
const api = new Api({ debug: false });
let frames = 0;
const finish = (code) => { try { api.disconnect(); } catch (e) {} process.exit(code); };
setTimeout(() => { console.error('timed out after 60 s'); finish(2); }, 60000);
api.on('frame', (data) => {
  const three = data.components['3d'];
  if (!three) return;
  const markers = three.markers.map((m) => (m.x === null ? null : [m.x, m.y, m.z]));
  console.log(JSON.stringify({ frame: data.frame, markers }));
  if (++frames >= Number(maxFrames)) finish(0);
});
api.on('end', () => finish(frames > 0 ? 0 : 3));
api.connect(Number(port), '127.0.0.1')
  .then(() => api.getParameters('3D'))
  .then((p) => {
    const labels = [].concat(p.the3d.labels).map((l) => String(l.name));
    console.log(JSON.stringify({ labels }));
    return api.streamFrames({ components: ['3D'], frequency: NaN });
  })
  .catch((e) => { console.error('qualisys-rt:', e && (e.data || e.message || e)); finish(4); });
