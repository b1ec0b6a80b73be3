// Small DOM helpers shared by the pages, and the sign-in field for servers with tokens.
import { token, setToken } from './api.js';

/** h('a', {href: '#', class: 'x'}, 'text', child) -> element. */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key.startsWith('on')) el.addEventListener(key.slice(2), value);
    else el.setAttribute(key, value === true ? '' : String(value));
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

/** Shows an error (ApiError or any Error) in the page's #error banner. */
export function showError(error, where = document.getElementById('error')) {
  console.error(error);
  if (!where) return;
  where.textContent = error && error.message ? error.message : String(error);
  where.hidden = false;
}

export function clearError(where = document.getElementById('error')) {
  if (where) { where.hidden = true; where.textContent = ''; }
}

/** Proto JSON omits zero values and writes int64 as strings: read both as numbers. */
export const num = (value) => (value === undefined || value === null || value === '' ? 0 : Number(value));

export function fixed(value, digits = 3) {
  return value === undefined || value === null ? '–' : num(value).toFixed(digits);
}

export function percent(value) {
  return value === undefined || value === null ? '–' : `${(100 * num(value)).toFixed(1)} %`;
}

export function stateBadge(state) {
  return h('span', { class: `state state-${(state || 'UNKNOWN').toLowerCase()}` }, state || '?');
}

export function missionLink(id, text = id) {
  return h('a', { href: `mission.html?id=${encodeURIComponent(id)}` }, text);
}

/**
 * The sign-in field in the page's header: shown when the server answered 401 (or a token is
 * kept, to sign out). Signing in keeps the token for this tab and reloads the page.
 */
function installSignIn() {
  const header = document.querySelector('header');
  if (!header || document.getElementById('sign-in')) return;
  const input = h('input', { id: 'token', type: 'password', placeholder: 'bearer token', autocomplete: 'off', size: 24 });
  const form = h('form', { id: 'sign-in', class: 'sign-in', hidden: !token() },
    token() ? h('button', { type: 'button', id: 'sign-out', onclick: () => { setToken(''); location.reload(); } }, 'Sign out')
      : [h('label', {}, 'Token ', input), h('button', { type: 'submit' }, 'Sign in')]);
  form.addEventListener('submit', (event) => {
    event.preventDefault();
    setToken(input.value.trim());
    location.reload();
  });
  header.append(form);
  window.addEventListener('uavrecon:unauthorized', () => {
    if (token()) setToken('');  // refused: forget it and ask again
    if (!form.hidden && form.contains(input)) return;  // already asking (pages poll): keep what is typed
    form.replaceChildren(h('label', {}, 'Token ', input), h('button', { type: 'submit' }, 'Sign in'));
    form.hidden = false;
  });
}

if (typeof document !== 'undefined') {
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', installSignIn);
  else installSignIn();
}

// The strategy of a spec as the viewer shows it: KNOWN_MODEL_COVERAGE is a baseline that is
// given the true mesh (issue 24), never to be read as an autonomous result.
// The strategy as the list, mission and compare pages show it: the known-model baseline says
// it was given the mesh, an external planner (issue 21) names itself once it has attached.
export function strategyLabel(spec, summary) {
  const strategy = spec?.planner?.strategy;
  if (!strategy) return '–';
  if (strategy === 'KNOWN_MODEL_COVERAGE') return 'KNOWN_MODEL_COVERAGE (baseline: knows the object)';
  if (strategy === 'EXTERNAL') {
    return summary?.external_planner_name ? `EXTERNAL (planner: ${summary.external_planner_name})` : 'EXTERNAL';
  }
  return strategy;
}
