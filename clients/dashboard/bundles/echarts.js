// The ECharts build the dashboard loads (vendor/echarts.min.js, global `echarts`): only the charts
// and components its pages use, bundled by esbuild at build time (CMakeLists.txt). The full
// build is 1.1 MB and its evaluation alone took 0.3-0.7 s of a study page's start here; this
// one is about half of it. A page that needs another chart or component adds it here.
import * as echarts from 'echarts/core';
import {LineChart, ParallelChart, ScatterChart} from 'echarts/charts';
import {GridComponent, LegendComponent, ParallelComponent, TooltipComponent, VisualMapContinuousComponent} from 'echarts/components';
import {CanvasRenderer} from 'echarts/renderers';

echarts.use([
  ScatterChart,                  // study scatter, Pareto front
  LineChart,                     // the Pareto front's line
  ParallelChart, ParallelComponent, VisualMapContinuousComponent,  // study parallel coordinates
  GridComponent, LegendComponent, TooltipComponent,
  CanvasRenderer,
]);

window.echarts = echarts;
