// The server's REST API (same origin). Every call throws an ApiError carrying the server's
// JSON {code, message} when the answer is not 2xx, so pages can show it as it came.
//
// A server started with --auth-tokens wants `Authorization: Bearer TOKEN` on every API call:
// the token the user gave (ui.js, the sign-in field) is kept in sessionStorage (this tab only,
// gone when it closes) and sent on every fetch; event streams carry it as ?access_token=,
// since EventSource cannot set headers. A 401 fires a `uavrecon:unauthorized` window event.

const TOKEN_KEY = 'uavrecon.token';

export function token() {
  try { return sessionStorage.getItem(TOKEN_KEY) || ''; } catch (_) { return ''; }
}

export function setToken(value) {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

function withAuth(options = {}) {
  const bearer = token();
  if (!bearer) return options;
  return { ...options, headers: { ...(options.headers || {}), Authorization: `Bearer ${bearer}` } };
}

export class ApiError extends Error {
  constructor(status, code, message) {
    super(`${code || 'HTTP ' + status}: ${message}`);
    this.status = status;
    this.code = code;
  }
}

async function check(response) {
  if (response.ok) return response;
  if (response.status === 401) window.dispatchEvent(new CustomEvent('uavrecon:unauthorized'));
  const text = await response.text();
  let code = `HTTP_${response.status}`;
  let message = text || response.statusText;
  try {
    const body = JSON.parse(text);
    if (body.code) code = body.code;
    if (body.message !== undefined) message = body.message;
  } catch (_) { /* not JSON: keep the text */ }
  throw new ApiError(response.status, code, message);
}

async function json(path, options = {}) {
  const response = await check(await fetch(path, withAuth(options)));
  return response.json();
}

/** `missions/abc` or `abc` -> `abc`. */
export function missionId(nameOrId) {
  return String(nameOrId).replace(/^missions\//, '');
}

const base = (id) => `/api/v1/missions/${encodeURIComponent(missionId(id))}`;

export function listMissions({ pageSize = 50, pageToken = '', filter = '' } = {}) {
  const q = new URLSearchParams({ page_size: String(pageSize) });
  if (pageToken) q.set('page_token', pageToken);
  if (filter) q.set('filter', filter);
  return json(`/api/v1/missions?${q}`);
}

export function getMission(id) {
  return json(base(id));
}

export function createMission(spec, id = '') {
  const q = id ? `?mission_id=${encodeURIComponent(id)}` : '';
  return json(`/api/v1/missions${q}`, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: typeof spec === 'string' ? spec : JSON.stringify(spec),
  });
}

// State-changing requests say Content-Type: application/json: the server refuses a POST
// without it, which keeps other web pages from driving it (docs/service.md, "Security").
const jsonPost = { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' };

export function cancelMission(id) {
  return json(`${base(id)}:cancel`, jsonPost);
}

export function deleteMission(id) {
  return json(base(id), { method: 'DELETE' });
}

export function compareMissions(id, referenceId) {
  const q = new URLSearchParams({
    name: `missions/${missionId(id)}`,
    reference_name: `missions/${missionId(referenceId)}`,
  });
  return json(`/api/v1/compare?${q}`, jsonPost);
}

export const artifactUrl = (id, name) => `${base(id)}/artifacts/${name}`;
export const cloudUrl = (id) => `${base(id)}/cloud.ply`;
export const liveCloudUrl = (id) => `${base(id)}/live_cloud.ply`;
export const eventsUrl = (id) => (token()
  ? `${base(id)}/events?access_token=${encodeURIComponent(token())}` : `${base(id)}/events`);

export async function fetchBinary(url) {
  const response = await check(await fetch(url, withAuth({ cache: 'no-store' })));
  return response.arrayBuffer();
}

export async function fetchText(url) {
  const response = await check(await fetch(url, withAuth({ cache: 'no-store' })));
  return response.text();
}

export const ENDED_STATES = new Set(['SUCCEEDED', 'FAILED', 'CANCELLED']);
