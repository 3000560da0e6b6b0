"""The browser viewer's static files (`static/`) and where three.js is found on disk."""
