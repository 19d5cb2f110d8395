"""Graph algorithms on the reduced state graph: one SCC, one acyclicity check, one covering walk.

Each is written once, over numpy arrays, in the subset of Python that numba
compiles; ``compiled=True`` runs the numba build (the compiled loop's graphs
have millions of edges), ``compiled=False`` the same function as Python, so
that small explorations never load numba.  Edges are rows ``(src, dst, actor)``
(an ``(ne, 3)`` array, or the flat ``array("i")`` the loops keep).
"""

from __future__ import annotations

import functools

import numpy as np


@functools.cache
def _jit(fn):
    import numba

    return numba.njit(cache=True, nogil=True)(fn)


def _run(fn, compiled: bool):
    return _jit(fn) if compiled else fn


def edge_rows(flat) -> np.ndarray:
    """The edges as an (ne, 3) int32 array (a view of a flat ``array("i")``, no copy)."""
    if isinstance(flat, np.ndarray):
        return flat.reshape(-1, 3)
    if not len(flat):
        return np.zeros((0, 3), np.int32)
    return np.frombuffer(flat, np.int32).reshape(-1, 3)


def _tarjan(nn, E, ne):
    """Strongly connected component label of every node (edges src == dst ignored); iterative Tarjan."""
    deg = np.zeros(nn + 1, np.int64)
    for k in range(ne):
        if E[k, 0] != E[k, 1]:
            deg[E[k, 0] + 1] += 1
    for v in range(nn):
        deg[v + 1] += deg[v]
    adj = np.empty(deg[nn], np.int64)
    fill = deg[:nn].copy()
    for k in range(ne):
        a = E[k, 0]
        if a != E[k, 1]:
            adj[fill[a]] = E[k, 1]
            fill[a] += 1
    index = np.full(nn, -1, np.int64)
    low = np.zeros(nn, np.int64)
    onstack = np.zeros(nn, np.bool_)
    label = np.full(nn, -1, np.int64)
    stack = np.empty(nn, np.int64)
    sp = 0
    cs_node = np.empty(nn, np.int64)
    cs_edge = np.empty(nn, np.int64)
    counter = 0
    nlab = 0
    for root in range(nn):
        if index[root] >= 0:
            continue
        top = 0
        cs_node[0] = root
        cs_edge[0] = deg[root]
        index[root] = counter
        low[root] = counter
        counter += 1
        stack[sp] = root
        sp += 1
        onstack[root] = True
        while top >= 0:
            v = cs_node[top]
            k = cs_edge[top]
            if k < deg[v + 1]:
                cs_edge[top] = k + 1
                w = adj[k]
                if index[w] < 0:
                    index[w] = counter
                    low[w] = counter
                    counter += 1
                    stack[sp] = w
                    sp += 1
                    onstack[w] = True
                    top += 1
                    cs_node[top] = w
                    cs_edge[top] = deg[w]
                elif onstack[w]:
                    if index[w] < low[v]:
                        low[v] = index[w]
            else:
                if low[v] == index[v]:
                    while True:
                        sp -= 1
                        w = stack[sp]
                        onstack[w] = False
                        label[w] = nlab
                        if w == v:
                            break
                    nlab += 1
                top -= 1
                if top >= 0:
                    u = cs_node[top]
                    if low[v] < low[u]:
                        low[u] = low[v]
    return label



def scc_labels(n_nodes: int, flat, ne: int | None = None, compiled: bool = True) -> np.ndarray:
    """Strongly connected component label of every node (edges src == dst ignored); iterative Tarjan."""
    E = edge_rows(flat)
    return _run(_tarjan, compiled)(n_nodes, E, len(E) if ne is None else ne)


def acyclic(n_nodes: int, flat, compiled: bool = True) -> bool:
    """True when the edges (self-loops ignored) have no cycle.

    Breadth-first numbering makes most graphs of terminating runs point
    forwards only (src < dst), which numpy checks at once; otherwise every
    strongly connected component must be a single node.
    """
    E = edge_rows(flat)
    if not (E[:, 0] >= E[:, 1]).any():
        return True
    label = scc_labels(n_nodes, E, compiled=compiled)
    return len(label) == 0 or int(label.max()) + 1 == n_nodes


def components_with_cycles(label, flat):
    """[(nodes, edges)] of the SCCs with at least two nodes, by smallest node.

    Nodes ascending, edges (src != dst, inside the component) in exploration order.
    """
    lab = np.asarray(label, np.int64)
    if not len(lab):
        return []
    cnt = np.bincount(lab)
    if not (cnt >= 2).any():
        return []
    keep = cnt[lab] >= 2
    nodes_all = np.flatnonzero(keep)
    e = edge_rows(flat)
    src, dst = e[:, 0].astype(np.int64), e[:, 1].astype(np.int64)
    sel = np.flatnonzero(keep[src] & (lab[src] == lab[dst]) & (src != dst))
    by_lab_n = nodes_all[np.argsort(lab[nodes_all], kind="stable")]
    by_lab_e = sel[np.argsort(lab[src[sel]], kind="stable")]
    out = []
    n_lab = lab[by_lab_n]
    e_lab = lab[src[by_lab_e]]
    n_cuts = np.flatnonzero(np.diff(n_lab)) + 1
    e_bounds = {}
    if len(by_lab_e):
        e_cuts = np.flatnonzero(np.diff(e_lab)) + 1
        starts = np.concatenate(([0], e_cuts))
        ends = np.concatenate((e_cuts, [len(by_lab_e)]))
        for s0, s1 in zip(starts.tolist(), ends.tolist()):
            e_bounds[int(e_lab[s0])] = (s0, s1)
    for chunk in np.split(by_lab_n, n_cuts):
        lb = int(lab[chunk[0]])
        s0, s1 = e_bounds.get(lb, (0, 0))
        ed = by_lab_e[s0:s1]
        out.append((chunk.tolist(), list(zip(src[ed].tolist(), dst[ed].tolist()))))
    out.sort(key=lambda ce: ce[0][0])
    return out


def _walk(nn, ptr, adj, entry):
    """``covering_walk`` on a graph in compressed rows (nodes 0..nn-1, each row ascending)."""
    nxt = ptr[:nn].copy()  # the next unused edge of each node
    left = ptr[nn]
    cap = 2 * left + 16
    walk = np.empty(cap, np.int64)
    walk[0] = entry
    w = 1
    cur = entry
    prev = np.full(nn, -1, np.int64)
    stamp = np.zeros(nn, np.int64)  # stamp[v] == round: v seen in this search
    queue = np.empty(nn, np.int64)
    path = np.empty(nn, np.int64)
    rnd = 0
    done = False
    while not done:
        if left > 0 and nxt[cur] < ptr[cur + 1]:
            v = adj[nxt[cur]]
            nxt[cur] += 1
            left -= 1
            if w == cap:
                bigger = np.empty(2 * cap, np.int64)
                bigger[:cap] = walk
                walk = bigger
                cap *= 2
            walk[w] = v
            w += 1
            cur = v
            continue
        if left == 0 and cur == entry:
            done = True
            continue
        # Breadth first from cur (successors in ascending order) to the nearest node that still has an
        # unused edge, or back to the entry once every edge is used.
        rnd += 1
        stamp[cur] = rnd
        prev[cur] = -1
        head = 0
        tail = 0
        queue[tail] = cur
        tail += 1
        found = -1
        while head < tail and found < 0:
            u = queue[head]
            head += 1
            for k in range(ptr[u], ptr[u + 1]):
                x = adj[k]
                if stamp[x] == rnd:
                    continue
                stamp[x] = rnd
                prev[x] = u
                if (left > 0 and nxt[x] < ptr[x + 1]) or (left == 0 and x == entry):
                    found = x
                    break
                queue[tail] = x
                tail += 1
        if found < 0:
            return walk[:0]  # not strongly connected
        plen = 0
        x = found
        while x != cur:
            path[plen] = x
            plen += 1
            x = prev[x]
        while w + plen > cap:
            bigger = np.empty(2 * cap, np.int64)
            bigger[:cap] = walk
            walk = bigger
            cap *= 2
        for k in range(plen - 1, -1, -1):
            walk[w] = path[k]
            w += 1
        cur = found
    return walk[:w]


def covering_walk(nodes, edges, compiled: bool = True) -> list[int]:
    """A closed walk from ``nodes[0]`` through every edge of a strongly connected graph.

    ``nodes`` ascending, ``edges`` (src, dst) pairs.  Greedy: take the smallest
    unused edge out of the current node; when none is left, go by a shortest
    path (smallest nodes first) to the nearest node that has one, and at the
    end back to the entry.  The walk is lifted step by step (and possibly
    several times) to concrete states, so its length is what a fair-cycle
    check and its trace cost.
    """
    nodes = np.asarray(nodes, np.int64)
    e = np.asarray(edges, np.int64).reshape(-1, 2)
    src = np.searchsorted(nodes, e[:, 0])
    dst = np.searchsorted(nodes, e[:, 1])
    nn = len(nodes)
    keys = np.unique(src * nn + dst)  # ascending, duplicates dropped: rows sorted by (src, dst)
    s, d = keys // nn, keys % nn
    ptr = np.zeros(nn + 1, np.int64)
    np.add.at(ptr, s + 1, 1)
    ptr = np.cumsum(ptr)
    local = _run(_walk, compiled)(nn, ptr, d.astype(np.int64), 0)
    if len(local) == 0:
        raise AssertionError("graph is not strongly connected")
    return nodes[local].tolist()
