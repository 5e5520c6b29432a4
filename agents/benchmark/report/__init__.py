"""The benchmark report: paper-style tables (Markdown, CSV, JSON), plots, images and index.html."""
