"""The event types and the event loop, all inside numba.

One pending event per particle: the earlier of its predicted collision (ev[i, E_COLL], the
partner and the partner's collision counter at prediction time, in ints[i]) and its next cell
crossing (ev[i, E_CROSS] and its direction).  Three things can happen when a slot comes due:

- a **cell crossing**: the particle moves to the next cell (wrapping around the box) and only the
  9 cells that just became neighbours are scanned; its predicted collision is kept;
- a **collision** whose partner has not collided since the prediction (its counter is unchanged):
  the collision rule is applied and both particles are predicted again over their 27 cells;
- an **invalid** collision (the partner collided in between): the particle is predicted again.

This is exact: a particle's slot is always later than or equal to its true next event with any
partner whose trajectory is unchanged since the prediction, and every partner that changed was
predicted against it at that moment (Lubachevsky 1991; Poeschel & Schwager, Computational
Granular Dynamics, ch. 3).  run() returns to Python after a given number of collisions.
"""

import math

from numba import njit, types
from numba.extending import intrinsic

from . import scheduler
from .cells import crossing, index, link, unlink, wrap
from .checks import EVENT_CAP, NO_EVENTS, OK, TIME_REVERSED
from .dynamics import collide, pair_time, stream
from .state import (
    A_NOW,
    E_COLL,
    E_CROSS,
    I_KEEP,
    I_NC,
    I_SPIN,
    K_CDIR,
    K_COUNT,
    K_CX,
    K_PARTNER,
    K_PCOUNT,
    P_BOX,
    P_ELL,
    P_SIG2,
    T_COLL,
    T_CROSS,
    T_EVENTS,
    T_INT_COLL,
    T_INVALID,
    T_TC,
    VX,
    X,
)

BORROWED_FIELDS = ("meminfo", "parent")  # of numba's array struct: nulled, so nothing is counted


@intrinsic
def borrow(typingctx, arr):
    """A view of arr without its meminfo, so passing it around costs no atomic reference counting.

    numba increfs and decrefs the array arguments of its calls; without the views the event loop
    runs about 8 % slower (numba 0.68; 60 % when it was written).  The views live only inside
    run() and predict_all(), while their State holds the arrays.  No private numba module: the
    intrinsic asks the array's data model (handed to codegen) where meminfo and parent sit and
    nulls them with the llvmlite IR builder it is given; a numba that renames them fails to
    compile, naming them.
    """
    if not isinstance(arr, types.Array):
        return None

    def codegen(context, builder, sig, args):
        model = context.data_model_manager[sig.args[0]]
        view = args[0]
        for name in BORROWED_FIELDS:
            k = model.get_field_position(name)
            null = view.type.elements[k](None)  # an llvmlite type called on None: its null constant
            view = builder.insert_value(view, null, k)
        return view

    return arr(arr), codegen


@njit
def _borrowed(s):
    """The State's arrays as borrowed views (see borrow), in State's field order."""
    return (
        borrow(s.p),
        borrow(s.w),
        borrow(s.ev),
        borrow(s.ints),
        borrow(s.tk),
        borrow(s.ti),
        borrow(s.toff),
        borrow(s.head),
        borrow(s.nxt),
        borrow(s.prv),
        borrow(s.prm),
        borrow(s.iprm),
        borrow(s.acc),
        borrow(s.tally),
    )


@njit(inline="always")
def _scan_cell(p, ints, head, nxt, prm, nc, acc, i, ox, oy, oz, now, best, who):
    """Earliest contact of i with the particles of the cell at offset (ox, oy, oz) from its own."""
    box = prm[P_BOX]
    cx, sx = wrap(ints[i, K_CX] + ox, nc, box)
    cy, sy = wrap(ints[i, K_CX + 1] + oy, nc, box)
    cz, sz = wrap(ints[i, K_CX + 2] + oz, nc, box)
    sig2 = prm[P_SIG2]
    j = head[index(cx, cy, cz, nc)]
    while j >= 0:
        if j != i:
            t = pair_time(p, i, j, sx, sy, sz, now, sig2, acc)
            if t < best:
                best, who = t, j
        j = nxt[j]
    return best, who


@njit(inline="always")
def _reseat(p, ev, ints, prm, tk, ti, toff, i, now):
    """New crossing of i and its place in the calendar."""
    ev[i, E_CROSS], ints[i, K_CDIR] = crossing(p, ints, i, prm[P_ELL], now)
    scheduler.update(tk, ti, toff, i, min(ev[i, E_COLL], ev[i, E_CROSS]))


@njit
def _predict(p, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, i, now):
    """Full prediction of i (streamed to now) over the 27 cells around it."""
    nc = iprm[I_NC]
    best, who = math.inf, -1
    for oz in range(-1, 2):
        for oy in range(-1, 2):
            for ox in range(-1, 2):
                best, who = _scan_cell(p, ints, head, nxt, prm, nc, acc, i, ox, oy, oz, now, best, who)
    ev[i, E_COLL] = best
    ints[i, K_PARTNER] = who
    if who >= 0:
        ints[i, K_PCOUNT] = ints[who, K_COUNT]
    _reseat(p, ev, ints, prm, tk, ti, toff, i, now)


@njit
def _cross(p, ev, ints, head, nxt, prv, prm, iprm, acc, tk, ti, toff, i, now):
    """Cell crossing of i: move it, scan the 9 new neighbour cells, keep its old candidate."""
    stream(p, i, now)
    nc, box = iprm[I_NC], prm[P_BOX]
    axis, up = ints[i, K_CDIR] >> 1, ints[i, K_CDIR] & 1
    step = 1 if up else -1
    unlink(i, index(ints[i, K_CX], ints[i, K_CX + 1], ints[i, K_CX + 2], nc), head, nxt, prv)
    k, shift = wrap(ints[i, K_CX + axis] + step, nc, box)
    ints[i, K_CX + axis] = k
    p[i, X + axis] -= shift  # leaving through the top face re-enters at the bottom
    link(i, index(ints[i, K_CX], ints[i, K_CX + 1], ints[i, K_CX + 2], nc), head, nxt, prv)
    best, who = ev[i, E_COLL], ints[i, K_PARTNER]
    for a in range(-1, 2):
        for b in range(-1, 2):
            if axis == 0:
                best, who = _scan_cell(p, ints, head, nxt, prm, nc, acc, i, step, a, b, now, best, who)
            elif axis == 1:
                best, who = _scan_cell(p, ints, head, nxt, prm, nc, acc, i, a, step, b, now, best, who)
            else:
                best, who = _scan_cell(p, ints, head, nxt, prm, nc, acc, i, a, b, step, now, best, who)
    if best < ev[i, E_COLL]:  # the same partner may come back: it can have moved and collided since
        ev[i, E_COLL] = best
        ints[i, K_PARTNER], ints[i, K_PCOUNT] = who, ints[who, K_COUNT]
    _reseat(p, ev, ints, prm, tk, ti, toff, i, now)


@njit(cache=True)
def predict_all(s):
    """Predict every particle from scratch (after set-up or new velocities) and build the calendar."""
    _predict_all(*_borrowed(s))
    scheduler.build(s.tk, s.ti, s.toff)


@njit
def _predict_all(p, w, ev, ints, tk, ti, toff, head, nxt, prv, prm, iprm, acc, tally):
    now = acc[A_NOW]
    for i in range(p.shape[0]):
        stream(p, i, now)
    for i in range(p.shape[0]):
        _predict(p, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, i, now)


@njit(cache=True)
def run(s, collisions, cap):
    """Process events until tally[T_COLL] reaches `collisions` or `cap` events were processed.

    Returns a status code: OK, EVENT_CAP, NO_EVENTS (nothing will ever happen) or TIME_REVERSED
    (an event earlier than the current time: a bug, never a result).
    """
    return _loop(*_borrowed(s), collisions, cap)


@njit
def _collision(p, v, w, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, tally, i, j, now):
    """Collision of i and j at now: the rule at contact, then both predicted afresh."""
    stream(p, j, now)
    if collide(p, v, w, i, j, now, prm, iprm[I_SPIN] != 0, iprm[I_KEEP], acc):
        tally[T_TC] += 1
    ints[i, K_COUNT] += 1
    ints[j, K_COUNT] += 1
    _predict(p, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, i, now)
    _predict(p, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, j, now)


@njit
def _loop(p, w, ev, ints, tk, ti, toff, head, nxt, prv, prm, iprm, acc, tally, collisions, cap):
    v = p[:, VX : VX + 3]
    done = 0
    status = OK
    coll = coll0 = tally[T_COLL]
    while coll < collisions:
        if done >= cap:
            status = EVENT_CAP
            break
        i, now = scheduler.top(tk, ti)
        if now == math.inf:
            status = NO_EVENTS
            break
        if now < acc[A_NOW]:
            status = TIME_REVERSED
            break
        acc[A_NOW] = now
        done += 1
        if ev[i, E_CROSS] <= ev[i, E_COLL]:
            _cross(p, ev, ints, head, nxt, prv, prm, iprm, acc, tk, ti, toff, i, now)
            tally[T_CROSS] += 1
            continue
        stream(p, i, now)
        j = ints[i, K_PARTNER]
        if ints[j, K_COUNT] != ints[i, K_PCOUNT]:
            tally[T_INVALID] += 1
            _predict(p, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, i, now)
            continue
        _collision(p, v, w, ev, ints, head, nxt, prm, iprm, acc, tk, ti, toff, tally, i, j, now)
        coll += 1
    tally[T_COLL] = coll
    tally[T_INT_COLL] += coll - coll0
    tally[T_EVENTS] += done
    return status
