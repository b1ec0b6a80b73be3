// The strategy labels the list, mission and compare pages show (web/js/ui.js), without a
// browser: the known-model baseline says it was given the mesh (issue 24), an external planner
// is named once it has attached (issue 21).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { strategyLabel } from '../../web/js/ui.js';

test('built-in strategies are shown by name', () => {
  assert.equal(strategyLabel({ planner: { strategy: 'HELIX' } }), 'HELIX');
  assert.equal(strategyLabel({}), '–');
});

test('the known-model baseline says it knows the object', () => {
  assert.equal(strategyLabel({ planner: { strategy: 'KNOWN_MODEL_COVERAGE' } }),
    'KNOWN_MODEL_COVERAGE (baseline: knows the object)');
});

test('an external planner is named from the summary once it attached', () => {
  const spec = { planner: { strategy: 'EXTERNAL' } };
  assert.equal(strategyLabel(spec), 'EXTERNAL');
  assert.equal(strategyLabel(spec, { external_planner_name: 'python-helix' }), 'EXTERNAL (planner: python-helix)');
});
