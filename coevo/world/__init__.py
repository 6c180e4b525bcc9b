"""Courses of line segments and the geometry the engines share."""

from coevo.world.course import Course, CourseError, course, load_course

__all__ = ["Course", "CourseError", "course", "load_course"]
