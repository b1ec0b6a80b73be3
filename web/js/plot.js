// Small canvas plots: line plots with axes and a legend, and the flight-phase bar.

const AXIS = '#8a96a8';
const GRID = '#263040';
const TEXT = '#c8d0dc';

function prepare(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const width = canvas.clientWidth || canvas.width;
  const height = canvas.clientHeight || canvas.height;
  if (canvas.width !== Math.round(width * ratio)) canvas.width = Math.round(width * ratio);
  if (canvas.height !== Math.round(height * ratio)) canvas.height = Math.round(height * ratio);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, width, height);
  return { ctx, width, height };
}

/** Round step for about `count` ticks over a span. */
function niceStep(span, count) {
  const raw = span / Math.max(1, count);
  const power = 10 ** Math.floor(Math.log10(raw || 1));
  const unit = raw / power;
  return (unit < 1.5 ? 1 : unit < 3.5 ? 2 : unit < 7.5 ? 5 : 10) * power;
}

function formatTick(value, step) {
  if (Math.abs(value) >= 10000) return `${(value / 1000).toFixed(0)}k`;
  const digits = Math.max(0, -Math.floor(Math.log10(step || 1)));
  return value.toFixed(Math.min(digits, 4));
}

/**
 * series: [{label, colour, points: [[x, y], ...], dashed}]. Options: title, xLabel, yMin,
 * yMax (fixed range; otherwise from the data, from 0).
 */
export function linePlot(canvas, series, { title = '', xLabel = '', yMin, yMax } = {}) {
  const { ctx, width, height } = prepare(canvas);
  const pad = { left: 56, right: 12, top: 22, bottom: 32 };
  const all = series.flatMap((s) => s.points);
  let x1 = Math.max(1, ...all.map((p) => p[0]));
  let y0 = yMin ?? Math.min(0, ...all.map((p) => p[1]));
  let y1 = yMax ?? Math.max(...all.map((p) => p[1]), y0 + 1e-9);
  if (!(y1 > y0)) y1 = y0 + 1;
  const plotW = width - pad.left - pad.right;
  const plotH = height - pad.top - pad.bottom;
  const sx = (x) => pad.left + (x / x1) * plotW;
  const sy = (y) => pad.top + plotH - ((y - y0) / (y1 - y0)) * plotH;

  ctx.font = '11px system-ui, sans-serif';
  ctx.fillStyle = TEXT;
  ctx.fillText(title, pad.left, 14);
  ctx.strokeStyle = GRID;
  ctx.lineWidth = 1;
  const yStep = niceStep(y1 - y0, 4);
  ctx.textAlign = 'right';
  for (let y = Math.ceil(y0 / yStep) * yStep; y <= y1 + 1e-12; y += yStep) {
    ctx.beginPath(); ctx.moveTo(pad.left, sy(y)); ctx.lineTo(width - pad.right, sy(y)); ctx.stroke();
    ctx.fillText(formatTick(y, yStep), pad.left - 4, sy(y) + 4);
  }
  const xStep = niceStep(x1, 6);
  ctx.textAlign = 'center';
  for (let x = 0; x <= x1 + 1e-9; x += xStep) {
    ctx.beginPath(); ctx.moveTo(sx(x), pad.top); ctx.lineTo(sx(x), pad.top + plotH); ctx.stroke();
    ctx.fillText(formatTick(x, xStep), sx(x), height - pad.bottom + 14);
  }
  ctx.fillText(xLabel, pad.left + plotW / 2, height - 4);
  ctx.strokeStyle = AXIS;
  ctx.strokeRect(pad.left, pad.top, plotW, plotH);

  ctx.lineWidth = 1.6;
  for (const s of series) {
    if (s.points.length === 0) continue;
    ctx.strokeStyle = s.colour;
    ctx.setLineDash(s.dashed ? [5, 3] : []);
    ctx.beginPath();
    s.points.forEach(([x, y], i) => (i ? ctx.lineTo(sx(x), sy(y)) : ctx.moveTo(sx(x), sy(y))));
    ctx.stroke();
  }
  ctx.setLineDash([]);

  ctx.textAlign = 'left';
  let lx = width - pad.right - 4;
  for (const s of [...series].reverse()) {
    const w = ctx.measureText(s.label).width;
    lx -= w + 22;
    ctx.fillStyle = s.colour;
    ctx.fillRect(lx, 8, 14, 3);
    ctx.fillStyle = TEXT;
    ctx.fillText(s.label, lx + 18, 14);
  }
}

export const PHASE_COLOURS = {
  TAKEOFF: '#4e79a7', HELIX_UP: '#59a14f', HELIX_DOWN: '#8cd17d', WAIT: '#bab0ac',
  INSPECTION: '#e15759', RETURN: '#f28e2b', DONE: '#76b7b2',
};

/** samples: [{t, phase}] in time order; draws one coloured band per phase run, with a legend. */
export function phaseBar(canvas, samples, tMax) {
  const { ctx, width, height } = prepare(canvas);
  const left = 56;
  const right = 12;
  const barH = 14;
  const end = Math.max(tMax || 0, samples.length ? samples[samples.length - 1].t : 0, 1);
  const sx = (t) => left + (t / end) * (width - left - right);
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillStyle = TEXT;
  ctx.fillText('phase', 8, barH - 2);
  const seen = new Set();
  for (let i = 0; i < samples.length;) {
    const phase = samples[i].phase || 'FLIGHT_PHASE_UNSPECIFIED';
    const t0 = i === 0 ? 0 : samples[i - 1].t;
    let j = i;
    while (j + 1 < samples.length && samples[j + 1].phase === samples[i].phase) j++;
    seen.add(phase);
    ctx.fillStyle = PHASE_COLOURS[phase] || '#555';
    ctx.fillRect(sx(t0), 2, Math.max(1, sx(samples[j].t) - sx(t0)), barH);
    i = j + 1;
  }
  let x = left;
  for (const phase of Object.keys(PHASE_COLOURS).filter((p) => seen.has(p))) {
    ctx.fillStyle = PHASE_COLOURS[phase];
    ctx.fillRect(x, barH + 8, 10, 10);
    ctx.fillStyle = TEXT;
    ctx.fillText(phase, x + 14, barH + 17);
    x += ctx.measureText(phase).width + 28;
  }
}
