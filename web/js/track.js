// A mission's time series, filled from metrics.csv rows or from live metrics events, and
// drawn into the page's plots.
import { num } from './ui.js';
import { linePlot, phaseBar } from './plot.js';

export class Track {
  constructor() {
    this.samples = []; // {t, points, recall, precision, denseRecall, ate, phase, tracking, truePos, estPos}
  }

  addCsvRow(r) {
    this.#push({
      t: num(r.sim_time_s), points: num(r.map_points), recall: num(r.recall), precision: num(r.precision),
      denseRecall: num(r.dense_recall), densePoints: num(r.dense_points),
      ate: num(r.ate_rmse_m), phase: r.phase, tracking: r.tracking_state, pendingNbvs: num(r.pending_nbvs),
      truePos: { x: num(r.true_x_m), y: num(r.true_y_m), z: num(r.true_z_m) },
    });
  }

  /** m: a MetricsSample from a metrics event. */
  addMetrics(m) {
    const pos = (pose) => (pose?.position_m ? { x: num(pose.position_m.x), y: num(pose.position_m.y), z: num(pose.position_m.z) } : null);
    this.#push({
      t: num(m.sim_time_s), points: num(m.map_points), recall: num(m.recall), precision: num(m.precision),
      denseRecall: num(m.dense_recall), densePoints: num(m.dense_points),
      ate: num(m.ate_rmse_m), phase: m.phase, tracking: m.tracking_state, pendingNbvs: num(m.pending_nbvs),
      truePos: pos(m.true_pose), estPos: pos(m.estimated_pose),
    });
  }

  #push(sample) {
    const last = this.samples[this.samples.length - 1];
    if (last && sample.t < last.t) return; // a replay overlapping what we have
    if (last && sample.t === last.t) this.samples[this.samples.length - 1] = sample;
    else this.samples.push(sample);
  }

  get last() {
    return this.samples[this.samples.length - 1];
  }

  series(key) {
    return this.samples.map((s) => [s.t, s[key]]);
  }

  path(key) {
    return this.samples.map((s) => s[key]).filter(Boolean);
  }
}

/** Draws the points, recall/precision and ATE plots and the phase bar of one track. */
export function drawTrackPlots(track, canvases, tMax) {
  linePlot(canvases.points, [{ label: 'map points', colour: '#4dabf7', points: track.series('points') }],
    { title: 'Map points', xLabel: 'sim time (s)' });
  linePlot(canvases.recall, [
    { label: 'recall', colour: '#3ddc84', points: track.series('recall') },
    { label: 'precision', colour: '#ffd43b', points: track.series('precision'), dashed: true },
    // The dense model is scored every dense.metrics_period_s: a step curve, absent when it is off.
    ...(track.samples.some((s) => s.densePoints > 0)
      ? [{ label: 'dense recall', colour: '#e056fd', points: track.series('denseRecall') }] : []),
  ], { title: 'Recall / precision', xLabel: 'sim time (s)', yMin: 0, yMax: 1 });
  linePlot(canvases.ate, [{ label: 'ATE RMSE (m)', colour: '#ff9f43', points: track.series('ate') }],
    { title: 'ATE RMSE (m)', xLabel: 'sim time (s)' });
  phaseBar(canvases.phase, track.samples.map((s) => ({ t: s.t, phase: s.phase })), tMax);
}
