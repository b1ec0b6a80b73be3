// Small DOM helpers shared by the pages.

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
