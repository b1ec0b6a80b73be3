// Starts a real uavrecon-server on free loopback ports with a temporary data folder, and
// small helpers to call its REST API from the test.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, createWriteStream } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.unref();
    server.on('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// extraArgs: more uavrecon-server flags (say --auth-tokens FILE).
export async function startServer({ binary, webDir, logPath, extraArgs = [] }) {
  const dataDir = mkdtempSync(join(tmpdir(), 'uavrecon-web-test-'));
  const port = await freePort();
  const args = ['--http-address', `127.0.0.1:${port}`, '--grpc-address', '127.0.0.1:0',
    '--data-dir', dataDir, '--web-dir', webDir, '--workers', '2', '--grace-period-s', '1', ...extraArgs];
  const child = spawn(binary, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  const log = createWriteStream(logPath);
  child.stdout.pipe(log);
  child.stderr.pipe(log);
  let exited = null;
  child.on('exit', (code, signal) => { exited = { code, signal }; });
  const base = `http://127.0.0.1:${port}`;
  const deadline = Date.now() + 30000;
  for (;;) {
    if (exited) throw new Error(`uavrecon-server exited early (${JSON.stringify(exited)}); see ${logPath}`);
    try {
      const r = await fetch(`${base}/healthz`);
      if (r.ok) break;
    } catch (_) { /* not listening yet */ }
    if (Date.now() > deadline) throw new Error(`uavrecon-server did not answer /healthz in 30 s; see ${logPath}`);
    await sleep(200);
  }
  return {
    base,
    dataDir,
    async stop() {
      if (!exited) {
        child.kill('SIGTERM');
        for (let i = 0; i < 100 && !exited; i++) await sleep(100);
        if (!exited) child.kill('SIGKILL');
      }
      rmSync(dataDir, { recursive: true, force: true });
    },
  };
}

// token: a bearer token for a server with --auth-tokens ('' for none).
export async function api(base, method, path, body, token = '') {
  const headers = method === 'GET' ? {} : { 'Content-Type': 'application/json' };
  if (token) headers.Authorization = `Bearer ${token}`;
  const r = await fetch(`${base}${path}`, {
    method,
    headers,
    body: body ? JSON.stringify(body) : undefined,
  });
  const text = await r.text();
  if (!r.ok) throw new Error(`${method} ${path}: HTTP ${r.status} ${text}`);
  return text ? JSON.parse(text) : {};
}

export async function waitForState(base, id, states, timeoutMs, token = '') {
  const deadline = Date.now() + timeoutMs;
  let mission;
  for (;;) {
    mission = await api(base, 'GET', `/api/v1/missions/${id}`, undefined, token);
    if (states.includes(mission.state)) return mission;
    if (Date.now() > deadline) {
      throw new Error(`mission ${id} still ${mission.state} after ${timeoutMs / 1000} s (wanted ${states})`);
    }
    await sleep(300);
  }
}
