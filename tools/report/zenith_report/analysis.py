"""The geometry the plots need to draw the written series: azimuth and elevation of vectors,
wraps and the sky window, fault intervals. No metric: the figures are the bench's."""
import numpy as np

ZENITH_MASK_DEG = 1.0  # azimuth is undefined at zenith and noise-dominated near it: not drawn


def az_el_deg(x, y, z):
    """Mount-frame azimuth (counter-clockwise from +x, [0, 360)) and elevation of vectors."""
    az = np.degrees(np.arctan2(y, x)) % 360.0
    el = np.degrees(np.arctan2(z, np.hypot(x, y)))
    return az, el


def mask_zenith(az, el):
    return np.where(el >= 90.0 - ZENITH_MASK_DEG, np.nan, az)


def unwrap_deg(az):
    """Azimuth made continuous in time (finite samples only): 359° → 1° is no full-scale jump."""
    out = az.copy()
    finite = np.isfinite(out)
    out[finite] = np.unwrap(out[finite], period=360.0)
    return out


def sky_window(*azimuths):
    """The lower edge of the azimuth range to draw site azimuths in: 0 ([0, 360), the cut at
    north) unless the track's circular mean lies within 90° of north, then -180 ([-180, 180),
    the cut at south), so that a track around north is not cut at every crossing."""
    values = np.concatenate([np.asarray(a, dtype=float) for a in azimuths] or [np.array([])])
    values = np.radians(values[np.isfinite(values)])
    if len(values) == 0:
        return 0.0
    mean = np.degrees(np.arctan2(np.sin(values).mean(), np.cos(values).mean())) % 360.0
    return -180.0 if mean < 90.0 or mean > 270.0 else 0.0


def split_at_wraps(az, *series, low=0.0):
    """Azimuth in [low, low + 360) made drawable as a line, and the series that go with it.

    Where two successive samples are more than 180° apart the short way crosses the range's
    edge (359° → 1°): the line is closed at the edge (360°), cut (a NaN in every array) and
    resumed at the other edge (0°), the other series (time, elevation) interpolated at the
    crossing. So no line runs across the plot, and on a polar plot the track stays unbroken.
    NaN samples are left as they are (they break the line already). Returns new arrays.
    """
    az = low + (np.asarray(az, dtype=float) - low) % 360.0
    series = [np.asarray(s, dtype=float) for s in series]
    step = np.diff(az)
    wraps = np.flatnonzero(np.abs(np.nan_to_num(step)) > 180.0)
    if len(wraps) == 0:
        return (az, *series)
    a, b = az[wraps], az[wraps + 1]
    up = b < a  # the short way goes up through low + 360 (359° → 1°), else down through low
    edge_before = np.where(up, low + 360.0, low)
    edge_after = np.where(up, low, low + 360.0)
    fraction = (edge_before - a) / (b - a + np.where(up, 360.0, -360.0))
    at = np.repeat(wraps + 1, 3)

    def cut(values, before, after):
        return np.insert(values, at, np.column_stack((before, np.full(len(wraps), np.nan),
                                                      after)).ravel())

    out = [cut(az, edge_before, edge_after)]
    for s in series:
        crossing = s[wraps] + fraction * (s[wraps + 1] - s[wraps])
        out.append(cut(s, crossing, crossing))
    return tuple(out)


def first_finite(*arrays):
    """Index of the first sample finite in every array, or None."""
    ok = np.logical_and.reduce([np.isfinite(a) for a in arrays])
    index = np.flatnonzero(ok)
    return int(index[0]) if len(index) else None


def runs(t_s, mask):
    """(start, end) times of the runs where mask is true; a run lasts to the next sample."""
    if len(t_s) == 0 or not mask.any():
        return []
    step = np.median(np.diff(t_s)) if len(t_s) > 1 else 0.01
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(t_s[a], t_s[b] + step) for a, b in zip(starts, ends)]
