# Table of contents of the book (Jupyter Book 1.x).
format: jb-book
root: book/intro
parts:
  - caption: Camera projection models
    numbered: true
    chapters:
      - file: book/01_pinhole
      - file: book/02_frames
      - file: book/03_projection_matrix
        sections:
          - file: book/03_projection_matrix_geometry
      - file: book/04_approximations
      - file: book/05_affine
      - file: book/06_rotations
        sections:
          - file: book/06_rotations_axis_angle
          - file: book/06_rotations_motion
      - file: book/07_invariants
      - file: book/08_images
        sections:
          - file: book/08_images_in_data
      - file: book/09_finite_camera
        sections:
          - file: book/09_finite_camera_poses
      - file: book/10_lenses
        sections:
          - file: book/10_lenses_calibration
  - caption: Practice
    chapters:
      - file: book/exercises
  - caption: Reference
    chapters:
      - file: book/notation
      - file: book/conventions
      - file: book/errata
      - file: book/ledger
      - file: book/api
      - file: book/references
