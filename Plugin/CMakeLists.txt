# VTK object-factory plugin and ParaView plugin: glue only (later issues).
