// The plots beside the 3D view (uPlot), each with a cursor line at the
// replay's time; a click on a plot seeks there.
import uPlot from 'uplot';

const COLORS = ['#d62728', '#1f77b4', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#7f7f7f', '#bcbd22'];

export function createPlots(container, plots, onSeek) {
  const items = [];
  for (const p of plots) {
    const el = document.createElement('div');
    el.className = 'plot';
    container.appendChild(el);
    const series = [{ label: 't [s]' }];
    // A desired torque (tau_d_*) is dashed, in the colour of its measured one (tau_*).
    const colorOf = new Map();
    p.series.forEach((name) => {
      const key = name.startsWith('tau_d_') ? 'tau_' + name.slice(6) : name;
      if (!colorOf.has(key)) colorOf.set(key, COLORS[colorOf.size % COLORS.length]);
      const desired = key !== name;
      series.push({ label: name, stroke: colorOf.get(key), width: desired ? 1.5 : 1.2, dash: desired ? [6, 4] : undefined, points: { show: false } });
    });
    const width = Math.max(300, container.clientWidth - 16);
    const u = new uPlot({
      title: p.title, width, height: 190, series,
      scales: { x: { time: false } },
      legend: { live: false },
      cursor: { drag: { x: false, y: false } },
    }, [Array.from(p.t), ...p.y.map((a) => Array.from(a))], el);
    const line = document.createElement('div');
    line.className = 'cursor';
    u.over.appendChild(line);
    u.over.addEventListener('click', (ev) => {
      const t = u.posToVal(ev.offsetX, 'x');
      if (Number.isFinite(t)) onSeek(t);
    });
    items.push({ u, line, el });
  }

  function setTime(t) {
    for (const { u, line } of items) {
      const x = u.valToPos(t, 'x');
      line.style.left = x.toFixed(1) + 'px';
      line.style.display = Number.isFinite(x) ? '' : 'none';
    }
  }

  function resize() {
    const width = Math.max(300, container.clientWidth - 16);
    for (const { u } of items) u.setSize({ width, height: 190 });
  }

  return { setTime, resize, items };
}
