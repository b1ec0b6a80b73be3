#!/usr/bin/env node
// A stand-in for uavrecon-server's HTTP side, for working on the viewer (and its tests)
// without the C++ build. Takes the server's flags:
//   node tests/web/mock_server.mjs --http-address 127.0.0.1:8099 --web-dir web [--fixture DIR] [--speed 5]
// DIR is a `uavrecon run --out` folder (default /tmp/ref900). Every created mission "runs"
// for its limits.max_sim_time_s at 5 sim seconds per wall second, replaying the fixture's
// metrics as SSE events and a growing prefix of its cloud as the live cloud. Only a
// development aid: the browser tests run against the real server.
import { createServer } from 'node:http';
import { readFileSync, existsSync, statSync } from 'node:fs';
import { join, extname, resolve } from 'node:path';

const flags = {};
for (let i = 2; i < process.argv.length; i += 2) flags[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const [host, port] = (flags['http-address'] || '127.0.0.1:8099').split(':');
const web = resolve(flags['web-dir'] || 'web');
const fixture = flags.fixture || '/tmp/ref900';
const SPEED = Number(flags.speed || 5);
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json' };
const file = (name) => readFileSync(join(fixture, name));
const rows = file('metrics.csv').toString().trim().split('\n').slice(1).map((l) => l.split(','));
const ply = file('cloud.ply');
const headerEnd = ply.indexOf('end_header\n') + 11;
const missions = new Map();
const ENDED = ['SUCCEEDED', 'FAILED', 'CANCELLED'];

function simTime(m) {
  if (m.state === 'PENDING' && Date.now() - m.created > 300) m.state = 'RUNNING';
  const t = Math.max(0, ((Date.now() - m.created - 300) * SPEED) / 1000);
  if (m.state === 'RUNNING' && t >= m.limit) {
    m.state = 'SUCCEEDED';
    const last = rows[Math.min(rows.length, m.limit) - 1];
    m.summary = { termination_reason: 'MAX_SIM_TIME', sim_time_s: m.limit, map_points: last[1], recall: +last[2], precision: +last[3], ate_rmse_m: +last[5] };
  }
  return Math.min(t, m.limit);
}
const samples = (m) => Math.min(rows.length, Math.floor(simTime(m)));
const view = (m) => { simTime(m); const { created, limit, ...rest } = m; return rest; };

function event(m, i) {
  const r = rows[i];
  return { sequence: String(i + 1), sim_time_s: +r[0], metrics: { sim_time_s: +r[0], map_points: r[1], recall: +r[2],
    precision: +r[3], ate_rmse_m: +r[5], phase: r[8], tracking_state: r[9],
    true_pose: { position_m: { x: +r[12], y: +r[13], z: +r[14] }, orientation: { w: 1 } },
    estimated_pose: { position_m: { x: +r[12] + 0.05, y: +r[13], z: +r[14] }, orientation: { w: 1 } } } };
}

function cloud(m) {
  const total = (ply.length - headerEnd) / 16;
  const n = Math.max(1, Math.floor((total * Math.max(1, samples(m))) / rows.length));
  const header = ply.subarray(0, headerEnd).toString().replace(/element vertex \d+/, `element vertex ${n}`);
  return Buffer.concat([Buffer.from(header), ply.subarray(headerEnd, headerEnd + 16 * n)]);
}

function send(res, status, body, type = 'application/json') {
  res.writeHead(status, { 'Content-Type': type });
  res.end(type === 'application/json' ? JSON.stringify(body) : body);
}
const error = (res, status, code, message) => send(res, status, { code, message });

function create(req, res, url) {
  let body = '';
  req.on('data', (c) => { body += c; });
  req.on('end', () => {
    let spec;
    try { spec = JSON.parse(body); } catch (e) { return error(res, 400, 'INVALID_ARGUMENT', `bad JSON: ${e.message}`); }
    if (spec.planner?.voxel_resolution_m !== undefined && spec.planner.voxel_resolution_m <= 0) {
      return error(res, 400, 'INVALID_ARGUMENT', `planner.voxel_resolution_m must be in (0, 50], got ${spec.planner.voxel_resolution_m}`);
    }
    const id = url.searchParams.get('mission_id') || `m${Date.now().toString(36)}`;
    if (!/^[a-z0-9-]{1,63}$/.test(id)) return error(res, 400, 'INVALID_ARGUMENT', `mission_id ${id} must match [a-z0-9-]{1,63}`);
    if (missions.has(id)) return error(res, 409, 'ALREADY_EXISTS', `mission ${id} exists`);
    const full = { seed: '1', ...spec,
      scene: { object: { shape: 'CYLINDER', cylinder: { radius_m: 1, height_m: 4.5 }, cuboid: { size_x_m: 2, size_y_m: 2, height_m: 4.5 }, dome: { radius_m: 1, wall_height_m: 3.5 }, ...spec.scene?.object },
        texture: { kind: 'SCRATCHED_METAL', ...spec.scene?.texture } },
      planner: { strategy: 'DENSITY_NBV', ...spec.planner } };
    const m = { name: `missions/${id}`, spec: full, state: 'PENDING', create_time: new Date().toISOString(),
      created: Date.now(), limit: spec.limits?.max_sim_time_s ?? 60 };
    missions.set(id, m);
    send(res, 200, view(m));
  });
}

function events(req, res, m) {
  res.writeHead(200, { 'Content-Type': 'text/event-stream', 'Cache-Control': 'no-store' });
  let next = Number(req.headers['last-event-id'] || 0);
  const tick = () => {
    for (; next < samples(m); next++) res.write(`id: ${next + 1}\ndata: ${JSON.stringify(event(m, next))}\n\n`);
    if (ENDED.includes(m.state)) {
      const done = { sequence: String(next + 1), completion: { state: m.state, summary: m.summary } };
      res.end(`id: ${next + 1}\ndata: ${JSON.stringify(done)}\n\n`);
      clearInterval(timer);
    }
  };
  const timer = setInterval(tick, 200);
  req.on('close', () => clearInterval(timer));
}

function artifact(res, m, name) {
  const n = samples(m);
  if (name === 'metrics.csv') {
    const lines = file('metrics.csv').toString().trim().split('\n');
    return send(res, 200, lines.slice(0, n + 1).join('\n') + '\n', 'text/csv');
  }
  if (name === 'cloud.ply') return send(res, 200, cloud(m), 'application/octet-stream');
  if (name.endsWith('.tum')) {
    const lines = file(name).toString().split('\n').filter((l) => l && Number(l.split(' ')[0]) <= n);
    return send(res, 200, lines.join('\n') + '\n', 'text/plain');
  }
  // nbvs.csv has no times: all of it once the whole fixture was replayed, else the header.
  const nbvs = file('nbvs.csv').toString();
  if (name === 'nbvs.csv') return send(res, 200, n >= rows.length ? nbvs : nbvs.split('\n')[0] + '\n', 'text/csv');
  if (name === 'summary.json') return send(res, 200, m.summary);
  return error(res, 404, 'NOT_FOUND', `no artifact ${name}`);
}

createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const path = url.pathname;
  if (path === '/healthz') return send(res, 200, 'ok', 'text/plain');
  if (path === '/api/v1/missions') {
    if (req.method === 'POST') return create(req, res, url);
    const state = (url.searchParams.get('filter') || '').match(/state=(\w+)/)?.[1];
    const list = [...missions.values()].reverse().map(view).filter((m) => !state || m.state === state);
    return send(res, 200, { missions: list });
  }
  const match = path.match(/^\/api\/v1\/missions\/([^/:]+)(:cancel)?(\/.*)?$/);
  if (match) {
    const [, id, cancel, rest = ''] = match;
    const m = missions.get(id);
    if (!m) return error(res, 404, 'NOT_FOUND', `mission missions/${id} not found`);
    if (cancel) { simTime(m); if (!ENDED.includes(m.state)) { m.state = 'CANCELLED'; m.limit = samples(m); } return send(res, 200, view(m)); }
    if (req.method === 'DELETE') { missions.delete(id); return send(res, 200, {}); }
    if (rest === '') return send(res, 200, view(m));
    if (rest === '/events') return events(req, res, m);
    if (rest === '/cloud.ply' || rest === '/live_cloud.ply') return artifact(res, m, 'cloud.ply');
    if (rest.startsWith('/artifacts/')) return artifact(res, m, rest.slice(11));
    return error(res, 404, 'NOT_FOUND', `${rest} not found`);
  }
  if (path === '/api/v1/compare') return send(res, 200, { icp_fitness: 0.93, pcl_mean_squared_distance_m2: 0.0004, converged: true });
  const target = join(web, path === '/' ? 'index.html' : path);
  if (target.startsWith(web) && existsSync(target) && statSync(target).isFile()) {
    return send(res, 200, readFileSync(target), types[extname(target)] || 'application/octet-stream');
  }
  error(res, 404, 'NOT_FOUND', path);
}).listen(Number(port), host, () => console.log(`mock on http://${host}:${port}/`));
