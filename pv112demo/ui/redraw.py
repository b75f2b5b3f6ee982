"""When the window draws, what one frame does, and how it reaches the screen.

Frames are drawn on demand (:func:`wants_frame`): after input, while a value is held, while
something between frames is due (:func:`idle`, :func:`wait_seconds`); an idle window draws
nothing. A frame (:func:`draw_frame`) lays out and builds ImGui's windows, re-renders the
views that changed, lets the canvas repaint what changed and times each phase
(:class:`~pv112demo.ui.frame.FramePhases`); :func:`show_frame` puts it on the screen: a swap,
or with a presenter only the repainted rectangles. The window
(:class:`pv112demo.ui.app.TutorApp`) keeps the attributes these read and write and forwards
moderngl-window's ``on_render`` and the main loop's calls here.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from imgui_bundle import imgui

from pv112demo import i18n
from pv112demo.ui.frame import FramePhases

if TYPE_CHECKING:
    from pv112demo.ui.app import TutorApp


def wants_frame(app: TutorApp) -> bool:
    """Whether the next loop iteration must draw (else the window waits for events).

    Also while ImGui still holds input events: it takes a key's press and release, or a
    typed character, one frame at a time (its trickled input queue), so a fast typist's
    last keys waited in it, unseen, for the next mouse move. While the desktop's file
    dialog is showing (its answer comes with no event). And once a minute while
    presenting, for the clock.
    """
    return (app.pending > 0 or app.state.held is not None or app.window_shot is not None
            or app.contexts.imgui.input_events_queue.size() > 0
            or app.files.dialog.native is not None  # polled for the desktop's answer
            or clock_text(app) != app.clock_shown)


def clock_text(app: TutorApp) -> str:
    """The lesson bar's clock as it should read now ("" when none is shown)."""
    p = app.state.presentation
    return p.clock_text() if p.on and app.state.lesson is not None else ""


def idle(app: TutorApp) -> None:
    """Between frames: what is due (the hint's check, the lab's file and battery).

    The Gouraud hint's check once the scene settled; the lab's watched file and its battery.
    A frame is drawn only if that changed what is shown (the hint's bar comes or goes, the
    lab's pictures): an idle window draws nothing.
    """
    if app.rooms.idle(app.state):
        app.wake()
    if app.gouraud.due_in() != 0.0:
        return
    st = app.state
    before = app.gouraud.answer
    if app.gouraud.check(st.scene, st.version, busy=st.history.gesture) != before:
        app.wake()


def wait_seconds(app: TutorApp, longest: float = 0.5) -> float:
    """How long an idle window may wait for events (until something between frames is due).

    The hint's check, the lab's file or battery: the soonest.
    """
    dues = [d for d in (app.gouraud.due_in(), app.rooms.due_in(app.state)) if d is not None]
    due = min(dues) if dues else None
    return longest if due is None else min(longest, max(due, 0.001))


def draw_frame(app: TutorApp, frame_time: float) -> None:
    """Draw one frame of the whole window: lay it out, repaint what changed, present."""
    start = time.perf_counter()
    app.frames += 1
    app.pending = max(0, app.pending - 1)
    st = app.state
    version = st.version
    i18n.use(st.lang)  # the language in use is the state's (a lesson may set it)
    app.contexts.use()
    app.apply_scale()
    app.views.render_seconds = 0.0
    app.views.sync = app.sync_phases
    app.fills = []
    app.input.new_frame(frame_time)
    imgui.new_frame()
    io = imgui.get_io()
    st.set_held(any(io.mouse_down[b] for b in range(3)))
    st.frame.start()
    app.gouraud.begin_frame()
    app.clock_shown = clock_text(app)
    app.draw_ui()
    imgui.render()
    app.views.render_requested(st)
    app.rooms.render_requested(st)
    built = time.perf_counter()
    views_built = app.views.render_seconds  # direct views render in the canvas's draw
    app.set_relative_mouse(st.frame.relative_drag)
    app.wnd.use()
    app.canvas.draw(imgui.get_draw_data(), tuple(app.fills),
                    app.views.take_changed() | app.rooms.take_changed())
    if app.sync_phases:
        app.ctx.finish()
    drawn = time.perf_counter()
    app.canvas.present(app.wnd.fbo)
    if app.sync_phases:
        app.ctx.finish()
    end = time.perf_counter()
    views = app.views.render_seconds
    app.last_phases = FramePhases(views, built - start - views_built,
                                  drawn - built - (views - views_built), end - drawn)
    if app.window_shot is not None:
        (path, replace), app.window_shot = app.window_shot, None
        # A failure goes to the status line; a file that appeared meanwhile is kept.
        app.files.save_png(app.read_window(), path, replace)
        app.wake()
    if st.version != version:
        app.wake()  # the UI changed the scene: show the result, then settle
    app.last_frame_ms = (time.perf_counter() - start) * 1000.0


def show_frame(app: TutorApp) -> None:
    """Show the frame just drawn (what ``run_loop`` calls after each; it polls events too).

    With a presenter only the rectangles the canvas repainted are copied to the window
    (all of it after an expose); otherwise the buffers are swapped.
    """
    if app.presenter is None:
        app.wnd.swap_buffers()
        return
    import glfw

    size = app.canvas.size
    if size != app.presented_size:
        # The back buffer keeps the size it had until a swap makes the window system look
        # at the window again (a copy never does): swap once, then draw all of it again.
        app.wnd.swap_buffers()
        app.presented_size = size
        app.canvas.invalidate()
        app.wake()
        return
    w, h = size
    app.presenter.present([(0, 0, w, h)] if app.exposed else app.canvas.stats.rects, h)
    app.exposed = False
    glfw.poll_events()
