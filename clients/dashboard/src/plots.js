// Plots: uPlot for lines (live optimisation history, analysis tables), ECharts for the study's
// scatter and parallel coordinates. Both libraries are classic scripts (globals uPlot, echarts).
import {h} from './dom.js';
import {fmtNumber} from './format.js';

const kPalette = ['#1f6fb2', '#e07b1a', '#2f9e5b', '#c23b3b', '#7b4fb3', '#8c6d31', '#d6589f', '#4b8f8c', '#5d6b7a', '#b5a22b'];
const kPlotHeight_px = 320;
const kMinWidth_px = 320;

export function colour(i) {
  return kPalette[i % kPalette.length];
}

function widthOf(el) {
  return Math.max(kMinWidth_px, Math.floor(el.clientWidth || el.parentElement?.clientWidth || 800));
}

// A uPlot line chart in `el`: series [{label, colour?, points?, dash?, scale?}], data
// [[x...], [y...]...]. Series of another unit go on their own scale: yAxes [{scale, label, log}]
// (default one axis 'y' labelled yLabel), the first on the left, the second on the right, and so
// on. Non-finite values are gaps. Returns {setData(data), destroy()}; resizes with its container.
const ticks = (_u, splits) => splits.map((v) => (v === null ? '' : fmtNumber(v)));
const kIntegerSteps = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000, 100000];

export function linePlot(el, {xLabel, yLabel, yAxes, series, data, height = kPlotHeight_px, logX = false, logY = false, points = false, integerX = false}) {
  const axesY = yAxes || [{scale: 'y', label: yLabel, log: logY}];
  const scales = {x: {time: false, distr: logX ? 3 : 1, log: 10}};
  for (const a of axesY) scales[a.scale] = {distr: a.log ? 3 : 1, log: 10};
  const opts = {
    width: widthOf(el),
    height,
    scales,
    axes: [
      {label: xLabel, stroke: '#334', grid: {stroke: '#e6e9ef'}, size: 44, values: ticks, ...(integerX ? {incrs: kIntegerSteps} : {})},
      ...axesY.map((a, i) => ({
        scale: a.scale, label: a.label, side: i % 2 ? 1 : 3, stroke: axesY.length > 1 ? colour(a.firstSeries ?? i) : '#334',
        grid: {show: i === 0, stroke: '#e6e9ef'}, size: 78, values: ticks,
      })),
    ],
    legend: {show: true, live: true},
    cursor: {drag: {x: true, y: false}},
    series: [
      {label: xLabel},
      ...series.map((s, i) => ({
        label: s.label,
        scale: s.scale || axesY[0].scale,
        stroke: s.colour || colour(i),
        width: 1.6,
        dash: s.dash,
        show: s.show ?? true,
        spanGaps: false,
        points: {show: s.points ?? points, size: 5},
      })),
    ],
  };
  const chart = new uPlot(opts, clean(data), el);
  const ro = new ResizeObserver(() => chart.setSize({width: widthOf(el), height}));
  ro.observe(el);
  return {
    setData: (d) => chart.setData(clean(d)),
    destroy: () => { ro.disconnect(); chart.destroy(); },
  };
}

function clean(data) {
  return data.map((col) => col.map((v) => (typeof v === 'number' && Number.isFinite(v) ? v : null)));
}

// Keeps at most maxPoints rows of columnar data, evenly strided, first and last kept.
export function decimate(columns, maxPoints) {
  const n = columns[0]?.length || 0;
  if (n <= maxPoints) return {columns, stride: 1};
  const stride = (n - 1) / (maxPoints - 1);
  const idx = [];
  for (let k = 0; k < maxPoints; ++k) idx.push(Math.round(k * stride));
  return {columns: columns.map((c) => idx.map((i) => c[i])), stride};
}

// ECharts as a classic script (global echarts), loaded once when a page first needs it, so that
// the pages without its plots do not wait for its 0.6 MB.
let echartsLoaded = null;
export function ensureEcharts() {
  if (window.echarts) return Promise.resolve(window.echarts);
  if (!echartsLoaded) {
    echartsLoaded = new Promise((resolve, reject) => {
      const script = h('script', {src: 'vendor/echarts.min.js'});
      script.addEventListener('load', () => resolve(window.echarts));
      script.addEventListener('error', () => {
        echartsLoaded = null;
        script.remove();
        reject(new Error('could not load vendor/echarts.min.js from the server'));
      });
      document.head.append(script);
    });
  }
  return echartsLoaded;
}

// An ECharts instance in `el` that follows its container's size: resolves to {chart, dispose()}.
// Before a setOption with data, call drawing(el, n): the element then says when it is drawn.
export async function echart(el, height = kPlotHeight_px + 60) {
  el.style.height = `${height}px`;
  await ensureEcharts();
  const chart = echarts.init(el, null, {renderer: 'canvas'});
  // data-drawn: the data-points count of the last setOption (data-points, set by the caller)
  // once ECharts has finished rendering it (painted, nothing progressive or animated left).
  chart.on('finished', () => { if (el.dataset.points) el.dataset.drawn = el.dataset.points; });
  // A ResizeObserver reports the size it finds when it starts observing, and a resize redraws the
  // whole chart (60 ms for 2000 lines here): only a real change of size is passed on.
  let size = [el.clientWidth, el.clientHeight];
  const ro = new ResizeObserver(() => {
    const now = [el.clientWidth, el.clientHeight];
    if (now[0] === size[0] && now[1] === size[1]) return;
    size = now;
    chart.resize();
  });
  ro.observe(el);
  return {chart, dispose: () => { ro.disconnect(); chart.dispose(); }};
}

export function drawing(el, points) {
  delete el.dataset.drawn;
  el.dataset.points = String(points);
}

const kLargeScatterPoints = 500;  // above it a scatter is drawn in ECharts' large mode
const kAxisName = {nameLocation: 'middle', nameTextStyle: {color: '#334', fontSize: 12}};

// Scatter of points [[x, y], ...] with axis labels (units in them).
export function scatterOption({xLabel, yLabel, points, name = 'rows', extra = []}) {
  return {
    animation: false,
    grid: {left: 90, right: 30, top: 40, bottom: 60},
    legend: extra.length ? {top: 4} : undefined,  // one series needs no legend
    tooltip: {trigger: 'item', formatter: (p) => `${xLabel}: ${p.value[0]}<br>${yLabel}: ${p.value[1]}`},
    xAxis: {type: 'value', name: xLabel, nameGap: 32, scale: true, axisLabel: {formatter: (v) => fmtNumber(v)}, ...kAxisName},
    yAxis: {type: 'value', name: yLabel, nameGap: 64, scale: true, axisLabel: {formatter: (v) => fmtNumber(v)}, ...kAxisName},
    series: [
      // Large mode above kLargeScatterPoints: the points drawn as one path (2000 symbols as
      // elements took 200-250 ms here, the one path a few ms); tooltips still find the point.
      {name, type: 'scatter', symbolSize: 5, data: points, itemStyle: {color: colour(0), opacity: 0.75},
       large: true, largeThreshold: kLargeScatterPoints},
      ...extra,
    ],
  };
}

// Parallel coordinates: axes [{name}], rows [[v0, v1, ...], ...]; lines coloured by the last axis.
export function parallelOption({axes, rows}) {
  const last = axes.length - 1;
  let lo = Infinity;
  let hi = -Infinity;
  for (const r of rows) if (Number.isFinite(r[last])) { lo = Math.min(lo, r[last]); hi = Math.max(hi, r[last]); }
  return {
    animation: false,
    parallel: {left: 110, right: 150, top: 60, bottom: 30, parallelAxisDefault: {
      nameLocation: 'end', nameGap: 16, nameTextStyle: {fontSize: 11, color: '#334'}, scale: true,
      axisLabel: {formatter: (v) => fmtNumber(v), fontSize: 10}}},
    parallelAxis: axes.map((a, i) => ({dim: i, name: a.name})),
    visualMap: Number.isFinite(lo) && hi > lo ? {
      type: 'continuous', min: lo, max: hi, dimension: last, right: 12, top: 'middle', calculable: true,
      itemHeight: 160, formatter: (v) => fmtNumber(v), textStyle: {fontSize: 10},
      inRange: {color: ['#1f6fb2', '#7fb7d9', '#f2c14e', '#e07b1a', '#c23b3b']},
    } : undefined,
    series: [{type: 'parallel', data: rows, lineStyle: {width: 1, opacity: 0.35}, smooth: false, progressive: 500}],
  };
}

export function plotBox(testid, title, note = '') {
  const body = h('div', {class: 'plot-body', testid});
  const noteEl = h('p', {class: 'plot-note'}, note);
  const box = h('section', {class: 'card plot-card'}, h('h3', {}, title), noteEl, body);
  return {box, body, noteEl};
}
