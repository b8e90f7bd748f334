"""Rendering of a kangaroo env: the Gymnasium render()/close() pair on MuJoCo's renderer, with the -v1 wires drawn
as capsules along their paths (kangaroo_gym.rendering), and the check that refuses a window without a display."""

from __future__ import annotations

import os
import sys

import gymnasium as gym
import mujoco

from .. import rendering


def check_display() -> None:
    """render_mode="human" opens a window: refuse it, with a Python error, where there is no display (GLFW would
    abort the process in a C assertion)."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise RuntimeError(
            "render_mode='human' needs a display, and this machine has none (DISPLAY and "
            "WAYLAND_DISPLAY are unset); use render_mode='rgb_array' (headless: MUJOCO_GL=egl)"
        )


class RenderMixin:
    """``render`` and ``close`` of ``KangarooEnv`` (the renderer is made on the first ``render`` call)."""

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' to gym.make")
            return None
        if self.mujoco_renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer  # imports OpenGL: only when rendering

            # -v1: MuJoCo's tendons hidden and the wires drawn as straight capsules (kangaroo_gym.rendering: the
            # 60 turns on each drum made a frame 40x slower).
            self._draw_wires = rendering.has_drums(self.model)
            self.mujoco_renderer = MujocoRenderer(
                self.model,
                self.data,
                self._default_camera_config,
                self._width,
                self._height,
                camera_name=self._camera_name,
                visual_options=dict(rendering.HIDE_TENDONS) if self._draw_wires else {},
            )
        if self._draw_wires:
            viewer = self.mujoco_renderer._get_viewer(self.render_mode)  # markers are drawn once, then cleared
            for pos, mat, size, rgba in rendering.wire_segments(self.model, self.data):
                viewer.add_marker(type=mujoco.mjtGeom.mjGEOM_CAPSULE, pos=pos, mat=mat, size=size, rgba=rgba)
        return self.mujoco_renderer.render(self.render_mode)

    def close(self):
        if self.mujoco_renderer is not None:
            self.mujoco_renderer.close()
            self.mujoco_renderer = None
