// Missions list: a table of missions (newest first), a state filter, paging, and the form.
import { listMissions, missionId } from './api.js';
import { h, showError, clearError, num, percent, fixed, stateBadge, missionLink, strategyLabel } from './ui.js';
import { setUpSubmitForm } from './submit_form.js';

const body = document.querySelector('#missions tbody');
const stateFilter = document.getElementById('state-filter');
const labelFilter = document.getElementById('label-filter');
const more = document.getElementById('more');
let nextToken = '';

function filterText() {
  const parts = [];
  if (stateFilter.value) parts.push(`state=${stateFilter.value}`);
  const label = labelFilter.value.trim();
  if (label) parts.push(`labels.${label}`);
  return parts.join(' AND ');
}

function row(mission) {
  const id = missionId(mission.name);
  const spec = mission.spec || {};
  const summary = mission.summary;
  return h('tr', { 'data-id': id },
    h('td', {}, missionLink(id), spec.display_name ? h('div', { class: 'muted' }, spec.display_name) : null),
    h('td', {}, stateBadge(mission.state), mission.error ? h('div', { class: 'error-text' }, mission.error) : null),
    h('td', {}, strategyLabel(spec, summary)),
    h('td', {}, spec.scene?.object?.shape ?? '–'),
    h('td', {}, spec.scene?.texture?.kind ?? '–'),
    h('td', { class: 'num points' }, summary ? num(summary.map_points).toLocaleString('en') : '–'),
    h('td', { class: 'num' }, summary ? percent(summary.recall) : '–'),
    h('td', { class: 'num' }, summary ? `${fixed(summary.sim_time_s, 0)} s` : '–'),
    h('td', { class: 'muted' }, mission.create_time ? new Date(mission.create_time).toLocaleString() : ''),
  );
}

export async function refresh({ append = false } = {}) {
  try {
    const page = await listMissions({ pageSize: 50, pageToken: append ? nextToken : '', filter: filterText() });
    clearError();
    const rows = (page.missions || []).map(row);
    if (append) body.append(...rows); else body.replaceChildren(...rows);
    nextToken = page.next_page_token || '';
    more.hidden = !nextToken;
    document.getElementById('empty').hidden = body.children.length > 0;
  } catch (error) {
    showError(error);
  }
}

stateFilter.addEventListener('change', () => refresh());
labelFilter.addEventListener('change', () => refresh());
document.getElementById('refresh').addEventListener('click', () => refresh());
more.addEventListener('click', () => refresh({ append: true }));
setInterval(() => {
  // Auto refresh only the first page, and only when the user has not paged on.
  if (document.getElementById('auto-refresh').checked && !nextToken) refresh();
}, 3000);

setUpSubmitForm(document.getElementById('submit-form'), () => refresh());
refresh();
