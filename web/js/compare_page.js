// Compare page: two ended missions' points and recall curves on shared plots, both clouds
// side by side, and the server's ICP fitness of the first against the second.
import {
  listMissions, getMission, compareMissions, missionId, artifactUrl, cloudUrl, fetchBinary, fetchText,
} from './api.js';
import { h, showError, clearError, fixed, strategyLabel } from './ui.js';
import { parsePly } from './ply.js';
import { parseCsv } from './tables.js';
import { Track } from './track.js';
import { linePlot } from './plot.js';
import { ReconView } from './recon_view.js';

const $ = (id) => document.getElementById(id);
const views = { a: new ReconView($('view-a')), b: new ReconView($('view-b')) };
const COLOUR = { a: '#4dabf7', b: '#ff9f43' };

async function fillChoices() {
  const page = await listMissions({ pageSize: 200, filter: 'state=SUCCEEDED' });
  const ids = (page.missions || []).map((m) => [missionId(m.name), m.spec?.display_name || strategyLabel(m.spec, m.summary)]);
  const params = new URLSearchParams(location.search);
  for (const key of ['a', 'b']) {
    const wanted = params.get(key);
    const options = ids.map(([mid, label]) => h('option', { value: mid, selected: mid === wanted }, `${mid} (${label})`));
    if (wanted && !ids.some(([mid]) => mid === wanted)) options.unshift(h('option', { value: wanted, selected: true }, wanted));
    $(key).replaceChildren(...options);
  }
  if (!params.get('b') && ids.length > 1) $('b').selectedIndex = 1;
}

async function loadOne(key, id) {
  const mission = await getMission(id);
  $(`title-${key}`).textContent = `${id} · ${strategyLabel(mission.spec, mission.summary)}`;
  views[key].setObject(mission.spec?.scene?.object);
  const [ply, csv] = await Promise.all([fetchBinary(cloudUrl(id)), fetchText(artifactUrl(id, 'metrics.csv'))]);
  views[key].setCloud(parsePly(ply));
  const track = new Track();
  parseCsv(csv).forEach((r) => track.addCsvRow(r));
  return track;
}

async function compare(a, b) {
  clearError();
  history.replaceState(null, '', `?a=${encodeURIComponent(a)}&b=${encodeURIComponent(b)}`);
  try {
    const [ta, tb] = await Promise.all([loadOne('a', a), loadOne('b', b)]);
    linePlot($('plot-points'), [
      { label: a, colour: COLOUR.a, points: ta.series('points') },
      { label: b, colour: COLOUR.b, points: tb.series('points') },
    ], { title: 'Map points', xLabel: 'sim time (s)' });
    linePlot($('plot-recall'), [
      { label: a, colour: COLOUR.a, points: ta.series('recall') },
      { label: b, colour: COLOUR.b, points: tb.series('recall') },
    ], { title: 'Recall', xLabel: 'sim time (s)', yMin: 0, yMax: 1 });
  } catch (error) {
    showError(error);
  }
  try {
    const result = await compareMissions(a, b);
    $('icp-fitness').textContent = fixed(result.icp_fitness, 4);
    $('icp-msd').textContent = `${fixed(result.pcl_mean_squared_distance_m2, 5)} m²`;
    $('icp-converged').textContent = result.converged ? 'yes' : 'no';
  } catch (error) {
    showError(error);
  }
}

$('pick').addEventListener('submit', (event) => {
  event.preventDefault();
  compare($('a').value, $('b').value);
});

fillChoices().then(() => {
  if ($('a').value && $('b').value) compare($('a').value, $('b').value);
}).catch(showError);
