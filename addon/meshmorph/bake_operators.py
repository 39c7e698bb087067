"""The bake's operators: Bake Morph and Stage Previews, both modal on a worker thread with progress and
Esc (worker.py; plain execute in background mode and from scripts). The jobs they run are bake.py's and
stages.py's; they call them through the module (bake.run, ...) so that tests can stand in for a part."""

import bpy

from . import bake, worker


class MESHMORPH_OT_bake(worker.ModalJob, bpy.types.Operator):
    """Bake the morph of the scene's source into its target as a new object with shape keys Basis, the
    in-betweens and Target, played by its morph control over the frame range (Esc cancels)"""

    bl_idname = "meshmorph.bake"
    bl_label = "Bake Morph"
    bl_options = {"REGISTER", "UNDO"}

    def job_prepare(self, context):
        return bake.prepare(context)

    def job_run(self, job, progress):
        return bake.run(job, progress)

    def job_finish(self, context, job, result):
        bake.finish(context, job, result)
        bake.include_frames(context.scene, job)

    def job_title(self, job):
        return f"Baking morph {job.source_name} to {job.target_name}"

    def job_cancelled(self, job):
        return f"{job.source_name}: bake cancelled; nothing was created"


class MESHMORPH_OT_stage_previews(worker.ModalJob, bpy.types.Operator):
    """Show the morph's stages side by side: each input simplified, its sphere or disk map, and the map
    after aligning the feature pairs (pairs marked; Esc cancels)"""

    bl_idname = "meshmorph.stage_previews"
    bl_label = "Stage Previews"
    bl_options = {"REGISTER", "UNDO"}

    def job_prepare(self, context):
        from . import stages

        return stages.prepare(context)

    def job_run(self, job, progress):
        from . import stages

        return stages.compute_stages(job, progress)

    def job_finish(self, context, job, result):
        from . import stages

        stages.build_previews(context, job, result)

    def job_title(self, job):
        return f"Stage previews of {job.source_name} and {job.target_name}"

    def job_cancelled(self, job):
        from . import stages

        return stages.cancelled_message(job)


class MESHMORPH_OT_update_export_keys(bpy.types.Operator):
    """Key the baked result's shape keys again from its morph control, after the control was retimed:
    the drivers play in Blender, exporters (glTF) read these keys"""

    bl_idname = "meshmorph.update_export_keys"
    bl_label = "Update Export Keys"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.meshmorph.role == "RESULT" and obj.data.shape_keys is not None

    def execute(self, context):
        from . import shape_keys

        obj = context.active_object
        frames = shape_keys.rekey(obj)
        if frames is None:
            self.report({"ERROR"}, f"{obj.name}: the morph control has no keyframes to follow")
            return {"CANCELLED"}
        self.report({"INFO"}, f"{obj.name}: shape keys keyed from the morph control over frames "
                              f"{frames[0]}-{frames[1]}")
        return {"FINISHED"}


CLASSES = (MESHMORPH_OT_bake, MESHMORPH_OT_stage_previews, MESHMORPH_OT_update_export_keys)

register, unregister = bpy.utils.register_classes_factory(CLASSES)
