"""Legends that never cover the data.

`place_legend(ax, *twins)` puts one legend for `ax` and its twin axes (twinx) where no
plotted curve, marker, line collection or patch (obstacles) of those axes crosses the
legend's box, in display coordinates: at the first of matplotlib's nine inside positions
that is free; else with headroom above the data (the y-limits raised by up to 45 %) at
the top; else outside the axes (to its right, or below its x label), clear of the other
axes. matplotlib's own loc="best" only lowers
the overlap and looks at one axes; this checks it. `covered(fig)` lists every legend that
crosses data of any axes of the figure (the plot tests assert it is empty).
"""

INSIDE = ["upper right", "upper left", "lower left", "lower right", "center right",
          "center left", "lower center", "upper center", "center"]


def _polylines(ax):
    """Every curve of `ax` as arrays of display points (lines, markers, line collections)."""
    import numpy as np

    out = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = np.asarray(line.get_xydata(), dtype=float)
        if len(xy) == 0:
            continue
        out.append(line.get_transform().transform(xy))
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        paths = coll.get_paths()
        transform = coll.get_transform()
        for p in paths:
            if len(p.vertices) > 0:
                out.append(transform.transform(p.vertices))
        offsets = coll.get_offsets()
        if len(offsets) > 0 and coll.get_offset_transform() is not None:
            out.append(coll.get_offset_transform().transform(np.asarray(offsets, dtype=float)))
    for patch in ax.patches:  # obstacles: their outline (a filled one: _inside_patch too)
        if patch.get_visible():
            for poly in patch.get_path().to_polygons(patch.get_transform()):
                out.append(poly)
    return out


def _inside_patch(ax, box):
    """Whether a corner or the centre of `box` lies inside a filled patch of `ax`."""
    x0, y0, x1, y1 = box
    points = [(x0, y0), (x0, y1), (x1, y0), (x1, y1), (0.5 * (x0 + x1), 0.5 * (y0 + y1))]
    for patch in ax.patches:
        if patch.get_visible() and patch.get_fill():
            path = patch.get_path()
            transform = patch.get_transform()
            if any(path.contains_point(p, transform) for p in points):
                return True
    return False


def _segment_hits_box(p, q, box):
    """Liang-Barsky: does the segment p-q cross the box (x0, y0, x1, y1)?"""
    x0, y0, x1, y1 = box
    t0, t1 = 0.0, 1.0
    dx, dy = q[0] - p[0], q[1] - p[1]
    for d, lo, hi, v in ((dx, x0, x1, p[0]), (dy, y0, y1, p[1])):
        if d == 0.0:
            if v < lo or v > hi:
                return False
            continue
        a, b = (lo - v) / d, (hi - v) / d
        if a > b:
            a, b = b, a
        t0, t1 = max(t0, a), min(t1, b)
        if t0 > t1:
            return False
    return True


def _crosses(polylines, box, clip):
    """Whether any visible piece (inside `clip`, the axes' box) of a polyline crosses `box`."""
    import math

    bx = (max(box[0], clip[0]), max(box[1], clip[1]), min(box[2], clip[2]), min(box[3], clip[3]))
    if bx[0] >= bx[2] or bx[1] >= bx[3]:
        return False  # the legend is outside the axes: nothing drawn there is clipped in
    for pts in polylines:
        prev = None
        for x, y in pts:
            if not (math.isfinite(x) and math.isfinite(y)):
                prev = None
                continue
            if bx[0] <= x <= bx[2] and bx[1] <= y <= bx[3]:
                return True
            if prev is not None and _segment_hits_box(prev, (x, y), bx):
                return True
            prev = (x, y)
    return False


def _box(artist, renderer):
    e = artist.get_window_extent(renderer)
    return (e.x0, e.y0, e.x1, e.y1)


PAD_PX = 4  # clearance kept between a placed legend and the nearest curve


def _free(axes, box, renderer):
    box = (box[0] - PAD_PX, box[1] - PAD_PX, box[2] + PAD_PX, box[3] + PAD_PX)
    clip = _box(axes[0], renderer)
    lines = [pl for a in axes for pl in _polylines(a)]
    return not _crosses(lines, box, clip) and not any(_inside_patch(a, box) for a in axes)


def _first_free(host, axes, handles, labels, locs, renderer, kwargs):
    for loc in locs:
        leg = host.legend(handles, labels, loc=loc, **kwargs)
        if _free(axes, _box(leg, renderer), renderer):
            return leg
        leg.remove()
    return None


def place_legend(ax, *twins, **kwargs):
    """One legend for `ax` and `twins`, on the topmost of them, where it covers no data."""
    axes = (ax,) + twins
    handles, labels = [], []
    for a in axes:
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    if not handles:
        return None
    host = axes[-1]
    fig = ax.figure
    fig.canvas.draw()  # the layout and the axes' limits as they will be saved
    renderer = fig.canvas.get_renderer()
    leg = _first_free(host, axes, handles, labels, INSIDE, renderer, kwargs)
    if leg is not None:
        return leg
    # Headroom: the data squeezed down, the legend above it (linear y-axes only).
    linear = [a for a in axes if a.get_yscale() == "linear"]
    limits = [a.get_ylim() for a in linear]
    if len(linear) == len(axes):
        for grow in (0.15, 0.3, 0.45):
            for a, (lo, hi) in zip(linear, limits):
                a.set_ylim(lo, hi + grow * (hi - lo))
            fig.canvas.draw()  # an equal-aspect axes settles its box and limits only here
            leg = _first_free(host, axes, handles, labels,
                              ["upper right", "upper left", "upper center"], renderer, kwargs)
            if leg is not None:
                return leg
        for a, lim in zip(linear, limits):
            a.set_ylim(*lim)
        fig.canvas.draw()
    # Outside: right of the axes and its twin's labels, else below its x label, where no
    # other axes (with its labels) is and, when possible, within the figure.
    tight = host.get_tightbbox(renderer).union([a.get_tightbbox(renderer) for a in axes])
    to_axes = ax.transAxes.inverted()
    right_x = to_axes.transform((tight.x1, 0.0))[0] + 0.02
    below_y = to_axes.transform((0.0, tight.y0))[1]
    others = [o.get_tightbbox(renderer) for o in fig.axes if o not in axes and o.get_visible()]
    fig_box = fig.bbox
    candidates = [dict(loc="upper left", bbox_to_anchor=(right_x, 1.0)),
                  dict(loc="upper center", bbox_to_anchor=(0.5, below_y),
                       ncol=min(len(handles), 3))]
    fallback = None
    for c in candidates:
        leg = host.legend(handles, labels, borderaxespad=0.0, **c, **kwargs)
        box = leg.get_window_extent(renderer)
        clear = not any(box.overlaps(o) for o in others)
        inside_fig = (box.x0 >= fig_box.x0 and box.x1 <= fig_box.x1 and box.y0 >= fig_box.y0
                      and box.y1 <= fig_box.y1)
        if clear and inside_fig:
            return leg
        leg.remove()
        if clear and fallback is None:
            fallback = c
    c = fallback if fallback is not None else candidates[-1]
    return host.legend(handles, labels, borderaxespad=0.0, **c, **kwargs)


def covered(fig):
    """[(legend's axes title or index, covered axes index)] for every legend that crosses
    data of some axes of `fig` (after a draw, in display coordinates)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legends = [(i, a.get_legend()) for i, a in enumerate(fig.axes) if a.get_legend() is not None]
    legends += [("figure", leg) for leg in fig.legends]
    out = []
    for where, leg in legends:
        box = _box(leg, renderer)
        for j, a in enumerate(fig.axes):
            if _crosses(_polylines(a), box, _box(a, renderer)) or _inside_patch(a, box):
                out.append((where, j))
    return out
