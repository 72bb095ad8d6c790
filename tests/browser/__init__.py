"""Browser tests of antibend explore (Debian's Chromium through pytest-playwright)."""
