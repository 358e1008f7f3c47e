# tests of the tag renderer (lib/synth/tag_renderer)
