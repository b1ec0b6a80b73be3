// Mission page: summary, downloads, the 3D view and the plots; follows a running mission live
// (SSE for metrics, NBVs, logs and the end; live_cloud.ply reloaded every few seconds), and
// shows an ended one from its stored artifacts.
import {
  getMission, cancelMission, deleteMission, missionId, artifactUrl, cloudUrl, liveCloudUrl,
  fetchBinary, fetchText, ENDED_STATES, token,
} from './api.js';
import { h, showError, num, fixed, percent, stateBadge, strategyLabel } from './ui.js';
import { parsePly } from './ply.js';
import { parseTum, parseCsv, nbvsFromCsv } from './tables.js';
import { ReconView } from './recon_view.js';
import { Track, drawTrackPlots } from './track.js';
import { followEvents } from './live.js';

const CLOUD_RELOAD_MS = 3000;
const POLL_MS = 5000;
const $ = (id) => document.getElementById(id);
const id = new URLSearchParams(location.search).get('id');

const view = new ReconView($('view'));
window.reconView = view; // for tests and the console
let track = new Track();
let nbvs = [];
let mission = null;
let live = null;
let cloudTimer = 0;
let pollTimer = 0;
let finalLoaded = false;
let redrawQueued = false;

const canvases = { points: $('plot-points'), recall: $('plot-recall'), ate: $('plot-ate'), phase: $('plot-phase') };

function tMax() {
  return num(mission?.spec?.limits?.max_sim_time_s) && !ENDED_STATES.has(mission?.state)
    ? Math.max(track.last?.t || 0, 10) : track.last?.t || 0;
}

function queueRedraw() {
  if (redrawQueued) return;
  redrawQueued = true;
  requestAnimationFrame(() => {
    redrawQueued = false;
    drawTrackPlots(track, canvases, tMax());
    const s = track.last;
    if (s) {
      $('stat-points').textContent = s.points.toLocaleString('en');
      $('stat-points').dataset.value = String(s.points);
      $('stat-recall').textContent = percent(s.recall);
      $('stat-precision').textContent = percent(s.precision);
      $('stat-ate').textContent = `${fixed(s.ate, 3)} m`;
      $('stat-time').textContent = `${fixed(s.t, 0)} s`;
      $('stat-phase').textContent = s.phase || '–';
      $('stat-tracking').textContent = s.tracking || '–';
    }
    $('stat-nbvs').textContent = String(nbvs.length);
    if (!finalLoaded) {
      view.setTrajectory('true', track.path('truePos'));
      view.setTrajectory('est', track.path('estPos'));
    }
  });
}

function showMission(m) {
  mission = m;
  const spec = m.spec || {};
  const object = spec.scene?.object?.shape || '?';
  $('title').textContent = spec.display_name ? `${missionId(m.name)} · ${spec.display_name}` : missionId(m.name);
  document.title = `uavrecon · ${missionId(m.name)}`;
  $('state').replaceChildren(stateBadge(m.state));
  $('subtitle').textContent = `${strategyLabel(spec, m.summary)} on a ${object.toLowerCase()} with ` +
    `${(spec.scene?.texture?.kind || '?').toLowerCase()} texture · seed ${spec.seed ?? 0} · created ` +
    `${m.create_time ? new Date(m.create_time).toLocaleString() : '?'}` + (m.error ? ` · error: ${m.error}` : '');
  $('compare-link').href = `compare.html?a=${encodeURIComponent(missionId(m.name))}`;
  $('cancel').hidden = ENDED_STATES.has(m.state);
  $('delete').hidden = !ENDED_STATES.has(m.state);
  view.setObject(spec.scene?.object);
  showSummary(m.summary);
  showDownloads(m);
}

function showSummary(summary) {
  const rows = summary ? Object.entries(summary).filter(([, v]) => typeof v !== 'object') : [];
  $('summary').replaceChildren(...rows.map(([k, v]) =>
    h('tr', {}, h('th', {}, k), h('td', {}, typeof v === 'number' ? +v.toFixed(4) : v))));
  if (summary) {
    $('stat-points').textContent = num(summary.map_points).toLocaleString('en');
    $('stat-points').dataset.value = String(num(summary.map_points));
    $('stat-recall').textContent = percent(summary.recall);
    $('stat-precision').textContent = percent(summary.precision);
    $('stat-ate').textContent = `${fixed(summary.ate_rmse_m, 3)} m`;
    $('stat-time').textContent = `${fixed(summary.sim_time_s, 0)} s`;
    $('stat-nbvs').textContent = String(num(summary.nbv_count));
    $('stat-dense-recall').textContent = hasDenseModel(summary) ? percent(summary.dense_recall) : '–';
  }
}

// The dense files exist when the model fused a keyframe (result_files.h).
const hasDenseModel = (summary) => num(summary?.dense_keyframes) > 0;

function showDownloads(m) {
  const mid = missionId(m.name);
  const files = [
    ['cloud.ply', cloudUrl(mid)], ['trajectory_true.tum', artifactUrl(mid, 'trajectory_true.tum')],
    ['trajectory_est.tum', artifactUrl(mid, 'trajectory_est.tum')], ['metrics.csv', artifactUrl(mid, 'metrics.csv')],
    ['nbvs.csv', artifactUrl(mid, 'nbvs.csv')], ['summary.json', artifactUrl(mid, 'summary.json')],
  ];
  if (hasDenseModel(m.summary)) {
    files.splice(1, 0, ['dense_cloud.ply', artifactUrl(mid, 'dense_cloud.ply')], ['mesh.ply', artifactUrl(mid, 'mesh.ply')]);
  }
  const ended = ENDED_STATES.has(m.state);
  $('downloads').replaceChildren(...files.map(([name, url]) => ended
    ? downloadLink(url, `${mid}-${name}`, name)
    : h('span', { class: 'button disabled', title: 'available when the mission has ended' }, name)));
}

// A plain link, or with a token (which a link cannot send) a fetch saved through a blob URL.
function downloadLink(url, fileName, text) {
  if (!token()) return h('a', { class: 'button', href: url, download: fileName }, text);
  return h('a', {
    class: 'button',
    href: '#',
    onclick: async (event) => {
      event.preventDefault();
      try {
        const blob = new Blob([await fetchBinary(url)]);
        const link = h('a', { href: URL.createObjectURL(blob), download: fileName });
        link.click();
        setTimeout(() => URL.revokeObjectURL(link.href), 60000);
      } catch (error) {
        showError(error);
      }
    },
  }, text);
}

function log(text, severity = 'INFO') {
  $('log').append(h('li', { class: `log-${severity.toLowerCase()}` }, text));
}

async function loadCloud(url) {
  const cloud = parsePly(await fetchBinary(url));
  view.setCloud(cloud);
  $('cloud-points').textContent = cloud.count.toLocaleString('en');
  $('cloud-points').dataset.value = String(cloud.count);
}

/** The dense model of an ended mission: its points and mesh, then the model switch enabled. */
async function loadDense() {
  const [cloud, mesh] = await Promise.all([
    fetchBinary(artifactUrl(id, 'dense_cloud.ply')).then(parsePly),
    fetchBinary(artifactUrl(id, 'mesh.ply')).then(parsePly),
  ]);
  view.setDenseCloud(cloud);
  view.setMesh(mesh);
  const triangles = mesh.indices ? mesh.indices.length / 3 : 0;
  $('dense-size').textContent = ` · dense: ${cloud.count.toLocaleString('en')} points, ${triangles.toLocaleString('en')} triangles`;
  $('dense-size').dataset.points = String(cloud.count);
  $('dense-size').dataset.triangles = String(triangles);
  for (const option of $('model').options) option.disabled = false;
  // mission.html?id=ID&model=dense|mesh opens on that model (a link to share).
  const wanted = new URLSearchParams(location.search).get('model');
  if (wanted === 'dense' || wanted === 'mesh') {
    $('model').value = wanted;
    view.setModel(wanted);
  }
}

function onEvent(event) {
  if (event.metrics) {
    track.addMetrics(event.metrics);
    if (event.metrics.true_pose) view.setVehicle(event.metrics.true_pose);
  } else if (event.nbv_plan) {
    const round = num(event.nbv_plan.round);
    nbvs = nbvs.concat((event.nbv_plan.views || []).map((v) => ({ ...v, round })));
    view.setNbvs(nbvs);
    log(`NBV round ${round}: ${(event.nbv_plan.views || []).length} views`);
  } else if (event.log) {
    log(`[${fixed(event.sim_time_s, 1)} s] ${event.log.text}`, event.log.severity || 'INFO');
  } else if (event.state_change) {
    const c = event.state_change;
    log(`[${fixed(event.sim_time_s, 1)} s] ${c.state || ''} ${c.phase || ''} ${c.reason || ''}`.trim());
    if (c.state && mission && c.state !== mission.state) {
      mission.state = c.state;
      $('state').replaceChildren(stateBadge(c.state));
    }
  } else if (event.completion) {
    log(`ended ${event.completion.state}${event.completion.error ? ': ' + event.completion.error : ''}`);
    finish();
  }
  queueRedraw();
}

function stopLive() {
  live?.close();
  live = null;
  clearInterval(cloudTimer);
  clearInterval(pollTimer);
}

async function finish() {
  stopLive();
  try {
    showMission(await getMission(id));
  } catch (error) {
    showError(error);
  }
  await loadFinal();
}

/** An ended mission: everything from the stored artifacts. */
async function loadFinal() {
  if (finalLoaded) return;
  finalLoaded = true;
  view.setVehicle(null);
  $('live-status').textContent = '';
  const problems = [];
  const attempt = async (what, fn) => {
    try { await fn(); } catch (error) { problems.push(`${what}: ${error.message}`); }
  };
  await Promise.all([
    attempt('cloud', () => loadCloud(cloudUrl(id))),
    hasDenseModel(mission?.summary) ? attempt('dense model', loadDense) : Promise.resolve(),
    attempt('metrics', async () => {
      const next = new Track();
      parseCsv(await fetchText(artifactUrl(id, 'metrics.csv'))).forEach((r) => next.addCsvRow(r));
      track = next;
    }),
    attempt('true trajectory', async () => view.setTrajectory('true', parseTum(await fetchText(artifactUrl(id, 'trajectory_true.tum'))))),
    attempt('estimated trajectory', async () => view.setTrajectory('est', parseTum(await fetchText(artifactUrl(id, 'trajectory_est.tum'))))),
    attempt('NBVs', async () => {
      nbvs = nbvsFromCsv(parseCsv(await fetchText(artifactUrl(id, 'nbvs.csv'))));
      view.setNbvs(nbvs);
    }),
  ]);
  if (problems.length) showError(new Error(`some results could not be loaded: ${problems.join('; ')}`));
  queueRedraw();
  if (mission?.summary) showSummary(mission.summary);
  document.body.dataset.loaded = 'final';
}

function startLive() {
  $('live-status').textContent = 'connecting…';
  live = followEvents(id, {
    onEvent,
    onStatus: (text) => { $('live-status').textContent = text; },
    onFailed: (message) => { $('live-status').textContent = message; },
  });
  const reloadCloud = async () => {
    if (mission?.state !== 'RUNNING') return;
    try {
      await loadCloud(liveCloudUrl(id));
    } catch (error) {
      if (error.status !== 404) $('live-status').textContent = `live cloud: ${error.message}`;
    }
  };
  cloudTimer = setInterval(reloadCloud, CLOUD_RELOAD_MS);
  reloadCloud();
  // A safety net beside the stream: notice the end even if the stream was refused.
  pollTimer = setInterval(async () => {
    try {
      const m = await getMission(id);
      if (m.state !== mission?.state) showMission(m);
      if (ENDED_STATES.has(m.state)) finish();
    } catch (error) {
      showError(error);
    }
  }, POLL_MS);
  document.body.dataset.loaded = 'live';
}

function setUpControls() {
  $('model').addEventListener('change', (e) => view.setModel(e.target.value));
  $('colour-mode').addEventListener('change', (e) => view.setColourMode(e.target.value));
  $('point-size').addEventListener('input', (e) => view.setPointSize(Number(e.target.value)));
  $('show-true').addEventListener('change', (e) => view.setTrajectoryVisible('true', e.target.checked));
  $('show-est').addEventListener('change', (e) => view.setTrajectoryVisible('est', e.target.checked));
  $('cancel').addEventListener('click', async () => {
    try { showMission(await cancelMission(id)); } catch (error) { showError(error); }
  });
  $('delete').addEventListener('click', async () => {
    if (!confirm(`Delete mission ${id} and its results?`)) return;
    try { await deleteMission(id); location.href = 'index.html'; } catch (error) { showError(error); }
  });
  window.addEventListener('resize', () => queueRedraw());
}

async function main() {
  setUpControls();
  if (!id) { showError(new Error('no mission id in the address (mission.html?id=...)')); return; }
  try {
    showMission(await getMission(id));
  } catch (error) {
    showError(error);
    return;
  }
  if (ENDED_STATES.has(mission.state)) await loadFinal(); else startLive();
}

main();
