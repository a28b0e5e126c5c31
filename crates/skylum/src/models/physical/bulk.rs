//! The physical sky's bulk path: [`ScatterTable`]'s, for the field's driver.

use super::ScatterTable;

/// The physical sky's own bulk functions, for the field's driver ([`crate::kernel::OwnBulk`]):
/// [`ScatterTable`]'s `evaluate_rows` and `eval_block` (its own arithmetic, plain
/// whatever the multiply-adds `M` of the task).
pub(crate) struct PhysicalBulk<'a>(pub(crate) &'a ScatterTable);

impl crate::kernel::BlockEval for PhysicalBulk<'_> {
    #[inline(always)]
    fn eval_block<M: crate::math::fastmath::Madd>(
        &self,
        zen: &[f64],
        az: &[f64],
        out: crate::bulk::Columns<'_>,
    ) {
        self.0
            .eval_block(zen, az, out.relative, out.luminance, out.x, out.y);
    }
}

impl crate::kernel::OwnBulk for PhysicalBulk<'_> {
    fn evaluate_rows(&self, rows: &crate::bulk::ZenithRows, out: &mut [crate::bulk::BulkSample]) {
        self.0.evaluate_rows(rows, out)
    }
}
