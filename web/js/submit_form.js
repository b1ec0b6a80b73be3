// The new-mission form: a partial MissionSpec from a few fields, or pasted JSON as it is.
import { createMission, missionId } from './api.js';
import { h, showError, clearError, missionLink } from './ui.js';

export function specFromFields(form) {
  const get = (name) => form.elements[name].value.trim();
  const spec = {
    scene: { object: { shape: get('shape') }, texture: { kind: get('texture') } },
    planner: { strategy: get('strategy') },
  };
  if (get('display_name')) spec.display_name = get('display_name');
  if (get('max_sim_time_s')) spec.limits = { max_sim_time_s: Number(get('max_sim_time_s')) };
  return spec;
}

export function setUpSubmitForm(form, onCreated) {
  const result = document.getElementById('submit-result');
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    result.textContent = 'submitting…';
    const pasted = form.elements.spec_json.value.trim();
    let spec;
    try {
      spec = pasted ? JSON.parse(pasted) : specFromFields(form);
    } catch (error) {
      result.textContent = '';
      showError(new Error(`the pasted spec is not JSON: ${error.message}`));
      return;
    }
    try {
      const mission = await createMission(spec, form.elements.mission_id.value.trim());
      clearError();
      const id = missionId(mission.name);
      result.replaceChildren('created ', missionLink(id), ` (${mission.state})`);
      result.dataset.created = id;
      onCreated?.(mission);
    } catch (error) {
      result.textContent = 'not created';
      showError(error);
    }
  });
}
