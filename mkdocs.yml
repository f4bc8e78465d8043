site_name: mazelab
site_description: A PyBullet digital twin of a maze-learning robot and the host loop that drives the twin or the real robot.
docs_dir: docs
strict: true
theme:
  name: material
  font: false
  features:
    - navigation.sections
    - content.code.copy
  palette:
    scheme: default
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Mazes: mazes.md
  - Learners and simulation: learners.md
  - The twin: twin.md
  - The firmware: firmware.md
  - Protocol: protocol.md
  - Vision: vision.md
  - How the vision works: vision-internals.md
  - Vision, measured: vision-measured.md
  - Lab runs: lab-runs.md
  - Lab runs, measured: lab-runs-measured.md
  - Speed: speed.md
  - Speed, each version: speed-history.md
  - Watching a run: view.md
  - Warm starts: warm-starts.md
  - Studies: studies.md
  - Architecture: architecture.md
  - Development: development.md
  - API reference:
      - learners: api/learners.md
      - mazelab.maze: api/maze.md
      - mazelab.link: api/link.md
      - mazelab.envs: api/envs.md
      - mazelab.vision: api/vision.md
  - Changelog: changelog.md
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            show_source: false
            show_root_heading: true
            members_order: source
            docstring_style: google
            filters: ["!^_"]
