"""The occupancy table of a scene (planner.prediction.Scene): every obstacle's occupied
s-interval per lane band and fine time, of kind VEHICLE (an agent's predicted boxes), STATIC
(must-stop lines, lane ends) or CONFLICT (the zone of an agent the ego must yield to).

Layout: all Entries are rows of one columnar table (`Occupancy`), which the search packs
without a Python loop (planner.search.pack); Scene.occ lists them as plain Python lists of Entry
per band and fine time (built on first access; `OccView`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from planner import scene_kernel as _sk

__all__ = ["VEHICLE", "STATIC", "CONFLICT", "Entry", "Occupancy", "OccBuilder", "OccView", "occupancy_order"]

VEHICLE, STATIC, CONFLICT = 0, 1, 2


class Entry:
    """Occupied s-interval of one obstacle in one band at one fine time (see planner.agent_prediction).

    rear_m / v_lo_mps: the worst case for a vehicle behind it (smallest rear over the predictions
    in the band, its speed along the ego path); front_m / v_hi_mps: the worst case for one ahead
    of it; *_nom: the nominal (constant-velocity) prediction, or the worst case where the nominal
    one is not in this band. Collision checks use the worst cases, the following cost, IDM and
    MOBIL the nominal values.
    """

    __slots__ = (
        "rear_m",
        "front_m",
        "v_lo_mps",
        "v_hi_mps",
        "rear_nom_m",
        "front_nom_m",
        "v_nom_mps",
        "rear",
        "kind",
        "agent",
    )

    def __init__(
        self,
        rear_m,
        front_m,
        v_lo_mps,
        v_hi_mps,
        rear,
        kind,
        agent,
        rear_nom_m=None,
        front_nom_m=None,
        v_nom_mps=None,
    ):
        self.rear_m = rear_m
        self.front_m = front_m
        self.v_lo_mps = v_lo_mps
        self.v_hi_mps = v_hi_mps
        self.rear_nom_m = rear_m if rear_nom_m is None else rear_nom_m
        self.front_nom_m = front_m if front_nom_m is None else front_nom_m
        self.v_nom_mps = v_lo_mps if v_nom_mps is None else v_nom_mps
        self.rear = rear
        self.kind = kind
        self.agent = agent

    def __repr__(self) -> str:
        return (
            f"Entry({self.agent} kind={self.kind} [{self.rear_m:.2f}, {self.front_m:.2f}] "
            f"nom [{self.rear_nom_m:.2f}, {self.front_nom_m:.2f}] v={self.v_lo_mps:.2f}..{self.v_hi_mps:.2f})"
        )


class Occupancy:
    """All Entries of a scene as columns, one row per (band, fine time, entry), rows sorted by
    (band index, j, rear_m, insertion order): the order of Scene.occ (a stable sort by rear_m of
    each list in insertion order). Band index bi = position of the band in Scene.bands; the rows
    of (bi, j) are ptr[bi * n_fine + j] : ptr[bi * n_fine + j + 1].

    vals[0..6]: rear_m, front_m, v_lo_mps, v_hi_mps, rear_nom_m, front_nom_m, v_nom_mps;
    rear (bool), kind, name (index into names, the Entry.agent strings, deduplicated);
    uid: the Entry a row belongs to (a static obstacle or conflict zone is one Entry in many
    lists; uids increase in insertion order, which is the tie-break of equal rear_m).
    """

    __slots__ = ("n_bands", "n_fine", "ptr", "cell", "vals", "rear", "kind", "name", "names", "uid")

    def __init__(self, n_bands, n_fine, ptr, cell, vals, rear, kind, name, names, uid):
        self.n_bands, self.n_fine = n_bands, n_fine
        self.ptr, self.cell, self.vals = ptr, cell, vals
        self.rear, self.kind, self.name, self.names, self.uid = rear, kind, name, names, uid

    def band_lists(self, bi: int, entry_of) -> list[list[Entry]]:
        """The n_fine Entry lists of band index bi; entry_of(row) gives the (shared) Entry."""
        return [self.cell_list(bi, j, entry_of) for j in range(self.n_fine)]

    def cell_list(self, bi: int, j: int, entry_of) -> list[Entry]:
        """The Entry list of band index bi at fine index j."""
        base = bi * self.n_fine + j
        return [entry_of(r) for r in range(self.ptr[base], self.ptr[base + 1])]


class OccBuilder:
    """Collects the rows of an Occupancy in insertion order (build_scene)."""

    def __init__(self, n_bands: int, n_fine: int) -> None:
        self.n_bands, self.n_fine = n_bands, n_fine
        self.chunks: list[tuple] = []  # (bi, j, vals (7, k), rear, kind, name, uid) arrays
        self.names: dict[str, int] = {}
        self.n_uid = 0

    def add_shared(self, bis, js, vals, rear: bool, kind: int, name: str) -> None:
        """Rows at band indices bis x fine indices js (every combination), all one Entry (one
        uid) with the 7 numbers vals (static obstacles, conflict zones)."""
        bis = np.asarray(bis, dtype=np.int64)
        js = np.asarray(js, dtype=np.int64)
        nj = len(js)
        if len(bis) == 0 or nj == 0:
            return
        k = len(bis) * nj
        bb = np.repeat(bis, nj)
        jj = np.empty((len(bis), nj), dtype=np.int64)  # np.tile(js, len(bis)), without its overhead
        jj[:] = js
        jj = jj.reshape(k)
        uid = np.empty(k, dtype=np.int64)
        uid.fill(self.n_uid)
        self.n_uid += 1
        v = np.empty((7, k))
        v[:] = np.asarray(vals, dtype=np.float64)[:, None]
        nm = self.names.setdefault(name, len(self.names))
        self.chunks.append((bb, jj, v, rear, kind, nm, uid))

    def add_rows(self, bb, jj, vals, rear: int, kind: int, name: str) -> None:
        """One Entry (uid) per row: band index bb[i], fine index jj[i], the values vals[:, i]
        (int64 arrays and a (7, len(bb)) array; an agent's boxes). rear: 0 none, 1 rear traffic,
        2 rear traffic in the ego's band at t = 0 where it was in it then (a follower: it cannot
        get ahead of the ego in that band; the compiled checks never count it there)."""
        k = len(bb)
        if k == 0:
            return
        uid = self.n_uid + np.arange(k, dtype=np.int64)
        self.n_uid += k
        nm = self.names.setdefault(name, len(self.names))
        self.chunks.append((bb, jj, vals, rear, kind, nm, uid))

    def finish(self) -> Occupancy:
        nb, n = self.n_bands, self.n_fine
        if self.chunks:
            bb = np.concatenate([c[0] for c in self.chunks])
            jj = np.concatenate([c[1] for c in self.chunks])
            vals = np.concatenate([c[2] for c in self.chunks], axis=1)
            uid = np.concatenate([c[6] for c in self.chunks])
            lens = [len(c[0]) for c in self.chunks]
            rear = np.repeat(np.array([int(c[3]) for c in self.chunks], dtype=np.int8), lens)
            kind = np.repeat(np.array([c[4] for c in self.chunks], dtype=np.int64), lens)
            name = np.repeat(np.array([c[5] for c in self.chunks], dtype=np.int64), lens)
        else:
            bb = jj = uid = kind = name = np.zeros(0, dtype=np.int64)
            vals = np.zeros((7, 0))
            rear = np.zeros(0, dtype=np.int8)
        cell = bb * n + jj
        order, ptr = occupancy_order(cell, vals[0], uid, nb * n)
        cell = cell[order]
        return Occupancy(
            nb, n, ptr, cell, np.ascontiguousarray(vals[:, order]), rear[order], kind[order],
            name[order], list(self.names), uid[order],
        )


def occupancy_order(cell, rear_m, uid, n_cells: int) -> tuple[np.ndarray, np.ndarray]:
    """The rows' order np.lexsort((uid, rear_m, cell)) and the pointers ptr of the sorted cells
    (Occupancy; scene_kernel.occupancy_order)."""
    return _sk.occupancy_order(cell, np.ascontiguousarray(rear_m, dtype=np.float64), uid, n_cells)


class OccView(Mapping):
    """Scene.occ: {offset: [Entry list per fine index]} built per band on first access; rows of
    one uid share one Entry object (as the lists of the reference code did)."""

    def __init__(self, occ: Occupancy, bands) -> None:
        self._o = occ
        self._index = {o: i for i, o in enumerate(bands)}
        self._lists: dict[int, list[list[Entry]]] = {}
        self._entries: dict[int, Entry] = {}
        self._vals = None

    def _entry(self, r: int) -> Entry:
        o = self._o
        u = int(o.uid[r])
        e = self._entries.get(u)
        if e is None:
            if self._vals is None:  # one row (now(): the few entries at t = 0)
                rr, ff, vlo, vhi, rn, fn, vn = o.vals[:, r].tolist()
                rear, kind, name = bool(o.rear[r]), int(o.kind[r]), int(o.name[r])
            else:
                v, rears, kinds, names = self._vals
                rr, ff, vlo, vhi, rn, fn, vn = v[r]
                rear, kind, name = bool(rears[r]), kinds[r], names[r]
            e = Entry(rr, ff, vlo, vhi, rear, kind, o.names[name], rn, fn, vn)
            self._entries[u] = e
        return e

    def __getitem__(self, offset: int) -> list[list[Entry]]:
        lists = self._lists.get(offset)
        if lists is None:
            if self._vals is None:  # whole bands (tests, inspection): convert all rows at once
                o = self._o
                self._vals = o.vals.T.tolist(), o.rear.tolist(), o.kind.tolist(), o.name.tolist()
            lists = self._lists[offset] = self._o.band_lists(self._index[offset], self._entry)
        return lists

    def now(self, offset: int) -> list[Entry]:
        """self[offset][0] without building the band's other lists (make_root, the fallback:
        all the compiled search's callers read)."""
        lists = self._lists.get(offset)
        if lists is not None:
            return lists[0]
        return self._o.cell_list(self._index[offset], 0, self._entry)

    def __iter__(self):
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)
