"""Render statistics, counted like POV-Ray's: rays by kind, time and throughput."""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass
class RenderStats:
    """Counters summed over all workers."""

    camera_rays: int = 0
    shadow_rays: int = 0
    reflected_rays: int = 0
    refracted_rays: int = 0
    seconds: float = 0.0
    workers: int = 1

    def add(self, other: RenderStats) -> None:
        self.camera_rays += other.camera_rays
        self.shadow_rays += other.shadow_rays
        self.reflected_rays += other.reflected_rays
        self.refracted_rays += other.refracted_rays

    @property
    def total_rays(self) -> int:
        return self.camera_rays + self.shadow_rays + self.reflected_rays + self.refracted_rays

    def as_dict(self) -> dict:
        d = asdict(self)
        d["total_rays"] = self.total_rays
        d["rays_per_second"] = self.total_rays / self.seconds if self.seconds > 0 else 0.0
        return d

    def report(self) -> str:
        """A block of text in the spirit of POV-Ray's render statistics."""
        rps = self.total_rays / self.seconds if self.seconds > 0 else float("nan")
        rows = [
            ("Camera rays", self.camera_rays),
            ("Shadow rays", self.shadow_rays),
            ("Reflected rays", self.reflected_rays),
            ("Refracted rays", self.refracted_rays),
            ("Total rays", self.total_rays),
        ]
        lines = ["Render statistics"] + [f"  {k:<16}{v:>14,d}" for k, v in rows]
        lines.append(f"  {'Render time':<16}{self.seconds:>13.3f}s  ({self.workers} worker"
                     f"{'s' if self.workers != 1 else ''})")
        lines.append(f"  {'Rays per second':<16}{rps:>14,.0f}")
        return "\n".join(lines)
